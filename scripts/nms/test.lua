-- A tiny test helper for Lua scenario tests: one line per check, and the
-- last line "N passed, N failed"; the script exits non-zero on failure.
local T = { passed = 0, failed = 0 }

function T.check(name, cond, why)
  if cond then
    T.passed = T.passed + 1
    print("ok   " .. name)
  else
    T.failed = T.failed + 1
    print("FAIL " .. name .. (why and (": " .. why) or ""))
  end
  return cond
end

function T.near(name, got, want, tol)
  local ok = type(got) == "number" and math.abs(got - want) <= tol
  return T.check(name, ok, ("got %s, want %s +- %s"):format(tostring(got), tostring(want), tostring(tol)))
end

function T.rel(name, got, want, rel)
  local ok = type(got) == "number" and math.abs(got - want) <= rel * math.abs(want)
  return T.check(name, ok, ("got %s, want %s within %g %%"):format(tostring(got), tostring(want), rel * 100))
end

-- runs a shell command, returns exit code and output
function T.sh(cmd)
  local p = io.popen(cmd .. " 2>&1; echo \"__rc=$?\"")
  local out = p:read("a")
  p:close()
  local rc = tonumber(out:match("__rc=(%d+)%s*$"))
  return rc, out:gsub("__rc=%d+%s*$", "")
end

-- the nms binary under test, for a child process: -D nms_bin= (tests/run.sh
-- passes it; build/asan under check-asan), else the binary running this test
function T.bin()
  if nms.params.nms_bin then return nms.params.nms_bin end
  local _, exe = T.sh("readlink /proc/$PPID/exe")
  return (exe:gsub("%s+$", ""))
end

function T.finish()
  print(("%d passed, %d failed"):format(T.passed, T.failed))
  if T.failed > 0 then os.exit(1) end
end

return T
