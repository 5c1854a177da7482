-- harness.lua — runs one Lua test file:  vrsh -q tests/harness.lua tests/test_x.lua
-- A test file calls test(name, fn) for each test; fn uses the checks below.
-- Each test prints "PASS name" or "FAIL name: why" (the protocol of tests/run.sh).
local file = assert(arg[1], "usage: vrsh tests/harness.lua TESTFILE")
local tests = {}

function test(name, fn) tests[#tests + 1] = { name = name, fn = fn } end

local function fmt(v) return type(v) == "number" and string.format("%.12g", v) or tostring(v) end

-- near(got, want, rtol [, atol [, what]]): |got - want| <= atol + rtol*|want|,
-- written so that a NaN (got, want or the tolerance) fails
function near(got, want, rtol, atol, what)
  atol = atol or 0
  if type(got) ~= "number" or type(want) ~= "number" or not (math.abs(got - want) <= atol + rtol * math.abs(want)) then
    error(string.format("%s%s, expected %s (rtol %g, atol %g)", what and (what .. " = ") or "",
      fmt(got), fmt(want), rtol, atol), 2)
  end
end

-- check(cond, message...): fail with the message when cond is false
function check(cond, ...)
  if not cond then error(select("#", ...) > 0 and string.format(...) or "check failed", 2) end
  return cond
end

-- fails(pattern, f, ...): f(...) must raise an error whose message matches pattern
function fails(pattern, f, ...)
  local ok, err = pcall(f, ...)
  if ok then error("expected an error matching '" .. pattern .. "', but the call succeeded", 2) end
  err = tostring(err)
  if not err:find(pattern) then
    error("error '" .. err .. "' does not match '" .. pattern .. "'", 2)
  end
  return err
end

-- tmpname(suffix): a fresh path under the system temp dir, removed at exit
local tmpfiles = {}
function tmpname(suffix)
  local p = os.tmpname(); os.remove(p)
  p = p .. (suffix or "")
  tmpfiles[#tmpfiles + 1] = p
  return p
end

local chunk, err = loadfile(file)
if not chunk then print("FAIL " .. file .. ": " .. err); os.exit(1) end
local ok, lerr = xpcall(chunk, debug.traceback)
if not ok then print("FAIL " .. file .. ": " .. tostring(lerr)); os.exit(1) end

local failed = 0
for _, t in ipairs(tests) do
  local tok, terr = xpcall(t.fn, function(m) return debug.traceback(tostring(m), 2) end)
  if tok then print("PASS " .. t.name)
  else failed = failed + 1; print("FAIL " .. t.name .. ": " .. tostring(terr):gsub("\n", "\n    ")) end
  io.stdout:flush()
  collectgarbage()
end
for _, p in ipairs(tmpfiles) do os.remove(p) end
os.exit(failed == 0 and 0 or 1)
