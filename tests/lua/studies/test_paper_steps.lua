-- scripts/paper_steps.lua: the Table's cells with each step as the analysed
-- stride. At the default step its sixth step is paper.lua's: 12 of 36 cells
-- (docs/RESULTS.md "At the default step") and NMS-ref's stance Pmax 135.8 W
-- (the make demo table's default column); steps 4 and 5 are 9 and 10.
local T = require("nms.test")
local bin = T.bin()
local out = nms.out_dir .. "/steps"
local rc, text = T.sh(("%s run %s/scripts/paper_steps.lua -o %s -D duration=10 -D from=4 -D to=6"):format(bin, nms.home, out))
T.check("paper_steps.lua runs", rc == 0, text)
local rows = {}
local f = io.open(out .. "/steps.csv")
local head = f and f:read("l")
for line in (f and f:lines() or function() return nil end) do
  local v = {}
  for x in line:gmatch("[^,]*") do v[#v + 1] = x end
  rows[tonumber(v[1])] = v
end
if f then f:close() end
T.check("steps.csv: a header and steps 4-6", head and head:find("^step,cells_within_10pct,ref_v,ref_pmax_W") and
  rows[4] and rows[5] and rows[6] and not rows[7], head)
T.check("step 4: 9 of 36, step 5: 10, step 6: 12 (paper.lua's sixth step)",
  rows[4] and rows[4][2] == "9" and rows[5][2] == "10" and rows[6][2] == "12",
  rows[6] and (rows[4][2] .. " " .. rows[5][2] .. " " .. rows[6][2]))
T.check("NMS-ref's sixth-step stance Pmax is the demo table's 135.8 W", rows[6] and rows[6][4] == "135.8",
  rows[6] and rows[6][4])
local bad_rc, bad = T.sh(("%s run %s/scripts/paper_steps.lua -o %s -D duraton=10"):format(bin, nms.home, out .. "_bad"))
T.check("a misspelt -D key is refused by name", bad_rc ~= 0 and bad:find("duraton", 1, true), bad)
T.finish()
