-- The passive Geyer 2010 body dropped from 5 cm onto Geyer's ground: no
-- muscles, only the soft joint limits. Extra contact points on the knees,
-- hips and head let the collapsed body come to rest as a heap, so that the
-- summed vertical ground force can be checked against its weight.
local scene = dofile(nms.home .. "/scenes/human.lua")
scene.name = "drop"
local function add(seg, pt, xy)
  for _, s in ipairs(scene.segments) do
    if s.name == seg then s.points[pt] = xy end
  end
  scene.contacts[#scene.contacts + 1] = { segment = seg, point = pt }
end
add("hat", "top", { 0.8, 0 })
add("hat", "hip", { 0, 0 })
add("hat", "chest", { 0.4, 0 })
add("thigh_l", "knee", { 0, 0 })
add("thigh_r", "knee", { 0, 0 })
add("thigh_l", "mid", { 0.25, 0 })
add("thigh_r", "mid", { 0.25, 0 })
add("shank_l", "mid", { 0.25, 0 })
add("shank_r", "mid", { 0.25, 0 })
-- both feet flat, the ball 5 cm above the ground, at rest
scene.initial = {
  root = "foot_l", point = "ball", pos = { 0, 0.05 }, angle_deg = 0, vx = 0,
  joints_deg = { ankle_l = 90, knee_l = 170, hip_l = 180, ankle_r = 90, knee_r = 170, hip_r = 180 },
}
-- a heap on the ground is the expected end: no fall detection
scene.fall = { joint_ranges = false, trunk = "hat" }
return scene
