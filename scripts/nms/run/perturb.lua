-- Perturbations and fall rules on top of the engine's methods
-- (engine/lua_perturb.c: sim:push, sim:clear_push, sim:pushes,
-- sim:set_velocity, sim:set_joint_rate, sim:set_belt_speed, sim:set_ground,
-- sim:fall). See docs/API.md, "Perturbations".
local P = {}
local methods = nms.core.sim_methods

-- sim:fall_rule(fn, every): fn(sim) is called every `every` steps (default
-- 8 = 1 ms at the human's step); when it returns a string (or true) the run
-- ends as a fall whose reason is "script rule: <that string>".
function methods.fall_rule(sim, fn, every)
  if type(fn) ~= "function" then error("sim:fall_rule(fn, every): fn must be a function", 2) end
  sim:on_step(function(s)
    local why = fn(s)
    if why then
      s:fall("script rule: " .. (type(why) == "string" and why or "true"))
      return "stop"
    end
  end, every or 8)
end

-- A ground profile: flat to x0, then a slope of `grade` (rise over run, e.g.
-- -0.05 for 5 % downhill) for `length` m, then flat. Optionally a step of
-- `step` m at x0 instead (grade = 0).
function P.slope(x0, grade, length, step)
  length = length or 100
  local prof = { { -100, 0 }, { x0, 0 } }
  if step and step ~= 0 then
    prof[#prof + 1] = { x0, step }
    prof[#prof + 1] = { x0 + length, step }
  else
    prof[#prof + 1] = { x0 + length, grade * length }
  end
  return prof
end

-- The push's impulse (N s) over a recorded series: sum of push_fx_N dt.
function P.impulse(series, dt)
  local ix, iy = 0, 0
  local fx, fy, t = series.push_fx_N, series.push_fy_N, series.t_s
  for i = 2, #t do
    ix = ix + fx[i] * (t[i] - t[i - 1])
    iy = iy + fy[i] * (t[i] - t[i - 1])
  end
  return ix, iy
end

return P
