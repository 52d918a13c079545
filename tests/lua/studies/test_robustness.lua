-- The robustness study (scripts/robustness.lua, nms.analysis.robustness_trials; issue 27),
-- run small end to end: NMS-ref and NMS-3, one stride, two phases, coarse
-- resolutions. Checks that the results are bit-identical for 1 and 2 workers,
-- one bisection by hand (a push at the first fallen impulse falls and one at
-- the last survived walks, each from a fresh sim run from t = 0, not from the
-- forked snapshot), the outputs, and that bad options are refused naming the
-- option (in process, and as a non-zero exit of the real binary).
local T = require("nms.test")
local RB = require("nms.analysis.robustness_trials")
local RR = require("nms.output.robustness_report")
local W = require("nms.model.walker")
local SF = require("nms.paper.springs")
local P = require("nms.paper.data")

local dir = nms.out_dir
nms.mkdir(dir)

local small = { configs = "ref,nms3", measures = "push,step,belt", warmup = 6, strides = 1, phases = 2,
  hold = 2.5, push_tol = 8, step_max = 0.16, step_tol = 0.04, belt_max = 1, belt_tol = 0.25, walk_m = 2 }
local function with(t, extra)
  local o = {}
  for k, v in pairs(t) do o[k] = v end
  for k, v in pairs(extra or {}) do o[k] = v end
  return o
end

local c0 = os.clock()
local o1 = RB.options(with(small, { workers = 1 }))
local r1 = RB.run(o1)
local o2 = RB.options(with(small, { workers = 2 }))
local r2 = RB.run(o2)
local csv1, csv2 = RR.csv(r1), RR.csv(r2)
T.check("workers = 1 and 2 give the same CSV, byte for byte", csv1 == csv2,
  "\n" .. csv1 .. "\n--- vs ---\n" .. csv2)
T.check("... and the same runs table (JSON)", nms.json.encode(r1.runs) == nms.json.encode(r2.runs))
local rows = 0
for _ in csv1:gmatch("\n") do rows = rows + 1 end
-- header + per config: 2 directions x 1 stride x 2 phases + step up/down + belt fast/slow
T.check("the CSV has one row per bisection (2 x 8 + header)", rows == 17, tostring(rows) .. " lines\n" .. csv1)

local ref, nms3
for _, r in ipairs(r1.runs) do
  if r.key == "ref" then ref = r elseif r.key == "nms3" then nms3 = r end
end
T.check("both configurations reached a steady gait", ref and not ref.error and nms3 and not nms3.error,
  tostring(ref and ref.error) .. " / " .. tostring(nms3 and nms3.error))

-- real values: a bracket of at most the resolution, inside the range, no open bracket
local ok_b, why = true, ""
for _, r in ipairs(r1.runs) do
  for _, mk in ipairs(o1.measures) do
    local list = {}
    if type(r[mk]) == "table" and r[mk][1] and r[mk][1][1] then
      for _, b in ipairs(r[mk][1]) do list[#list + 1] = b end
    else
      list[1] = r[mk]
    end
    for _, b in ipairs(list) do
      local kind = mk:match("^(%a+)_")
      local tol, mx = o1[kind .. "_tol"], o1[kind .. "_max"]
      local closed = b.fell and b.fell - b.survived <= tol + 1e-12 and b.survived >= 0 and b.fell <= mx
      -- an open bracket: the top of the range itself was survived
      if not (closed and not b.open or b.open and b.survived == mx and b.fell == nil) then
        ok_b = false
        why = why .. ("%s %s: survived %s fell %s open %s; "):format(r.name, mk, tostring(b.survived), tostring(b.fell), tostring(b.open))
      end
    end
  end
end
T.check("every bisection closed to its resolution inside [0, max] (or survived max: open)", ok_b, why)
local bf = ref.push_fwd[1][1]
T.check("NMS-ref at the left heel strike survives a forward push of at least 8 N s and falls below 60 N s",
  bf.survived >= 8 and bf.fell < 60, ("survived %g, fell %g"):format(bf.survived, bf.fell))
T.check("the fall that closed the bracket has its reason and time", type(bf.fall_reason) == "string"
  and type(bf.fall_time_s) == "number" and bf.fall_time_s > ref.push_t_s[1][1], tostring(bf.fall_reason))

-- one bisection by hand, from a fresh sim run from t = 0 to the push
local function by_hand(key, t_push, impulse, sign)
  local springs = SF.springs({ springs = "paper" })
  local sim = W.build({ muscles = SF.muscles(P.config(key), springs, {}) })
  sim:run(t_push)
  local F = impulse / (2 * o1.width / math.pi)
  sim:push({ segment = "hat", force = { sign * F, 0 }, start = sim:time(), duration = o1.width, profile = "half_sine" })
  sim:run(o1.hold)
  return sim:status() == "running"
end
local tp = ref.push_t_s[1][1]
T.check(("by hand: a forward push of %.3f N s (the first fall) at %.3f s falls"):format(bf.fell, tp),
  by_hand("ref", tp, bf.fell, 1) == false)
T.check(("by hand: a forward push of %.3f N s (the last survived) walks"):format(bf.survived),
  by_hand("ref", tp, bf.survived, 1) == true)
-- NMS-3: the first closed bracket of its pushes (backward first; one that
-- survived the range's top has no fall to check)
local bb, tp3, dir3, sign3
for _, d in ipairs({ { "push_bwd", -1, "backward" }, { "push_fwd", 1, "forward" } }) do
  for p = 1, #nms3[d[1]][1] do
    local b = nms3[d[1]][1][p]
    if not bb and b.fell then bb, tp3, dir3, sign3 = b, nms3.push_t_s[1][p], d[3], d[2] end
  end
end
T.check("NMS-3 has a closed push bracket to check by hand", bb ~= nil)
if bb then
  T.check(("by hand: NMS-3, %s %.3f N s at %.3f s falls"):format(dir3, bb.fell, tp3),
    by_hand("nms3", tp3, bb.fell, sign3) == false)
  T.check(("by hand: NMS-3, %s %.3f N s walks"):format(dir3, bb.survived), by_hand("nms3", tp3, bb.survived, sign3) == true)
end

-- the outputs
local paths = RR.write(r1, dir .. "/small")
local read = nms.read_file
T.check("robustness.csv written as RR.csv", read(dir .. "/small/robustness.csv") == csv1)
local j = nms.read_json(dir .. "/small/robustness.json")
T.check("robustness.json: one sentence per configuration", type(j.sentences) == "table" and #j.sentences == 2
  and j.sentences[2].text:find("NMS-3", 1, true) ~= nil, nms.json.encode(j.sentences))
T.check("robustness.json read back (-D from=) gives the same CSV", RR.csv(RR.load(dir .. "/small/robustness.json")) == csv1)
local ans = RR.answer(r1) or ""
T.check("the one-line answer classifies every measure for NMS-3 against NMS-ref",
  ans:find("in all 1 spring configurations", 1, true) ~= nil or ans:find("mixed:", 1, true) ~= nil, ans)
T.check("robustness.json carries the answer", j.answer == ans, tostring(j.answer))
local md = read(dir .. "/small/robustness.md") or ""
T.check("robustness.md: the table has NMS-ref's forward mean", md:find(("| %.1f |"):format(ref.summary.push_fwd.mean), 1, true) ~= nil, md)
local svg = read(dir .. "/small/push_seed_ref_ref.svg") or ""
T.check("a polar plot per configuration (SVG with both curves and the human bound)",
  select(2, svg:gsub("<polyline", "")) == 2 and svg:find("Vlutters", 1, true) ~= nil and #paths == 5, #paths .. " files")
local html = RR.index_html(dir, "small")
T.check("the index-page section reads robustness.json", html and html:find("<b>NMS-3</b>", 1, true) ~= nil, tostring(html))
T.check("no index-page section without robustness.json", RR.index_html(dir, "absent") == nil)

-- bad options: refused naming the option
local function refused(flag, value, want)
  local saved = nms.params[flag]
  nms.params[flag] = value
  local ok, err = pcall(RB.options, with(small))
  nms.params[flag] = saved
  T.check(("-D %s=%s is refused: %s"):format(flag, tostring(value), want), not ok and tostring(err):find(want, 1, true) ~= nil,
    tostring(err))
end
refused("configs", "ref,nms9", "-D configs=ref,nms9: unknown configuration 'nms9'")
refused("push_tol", -1, "-D push_tol=-1: must be in")
refused("width", 0 / 0, "-D width=")
refused("hold", "abc", "-D hold=abc: must be a finite number")
refused("measures", "push,wind", "unknown measure 'wind'")
refused("gains", "no_such_set", "-D gains=no_such_set")
refused("push_tol", 200, "-D push_tol=200: must be below -D push_max=100")
local bin = T.bin()
local rc, out = T.sh(("%s run %s/scripts/robustness.lua -o %s/bad -D configs=nms7"):format(bin, nms.home, dir))
T.check("the script exits non-zero on an unknown configuration, naming it", rc ~= 0 and out:find("nms7", 1, true) ~= nil,
  "exit " .. tostring(rc) .. ": " .. out)
rc, out = T.sh(("%s run %s/scripts/robustness.lua -o %s/bad -D push_tol=nan"):format(bin, nms.home, dir))
T.check("... and on -D push_tol=nan", rc ~= 0 and out:find("push_tol", 1, true) ~= nil, "exit " .. tostring(rc) .. ": " .. out)
print(("(%.1f s of CPU in this process; the forked workers' not counted)"):format(os.clock() - c0))
T.finish()
