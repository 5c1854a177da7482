-- api_fuzz.lua — random calls of every Lua entry point with hostile values.
-- usage: vrsh -q tests/fuzz/api_fuzz.lua [N [SEED]]  (or dofile: returns run(N, seed),
-- which tests/test_api_fuzz.lua calls in make check)
-- Each call gets 0-3 arguments drawn from a pool of bad values (NaN, inf,
-- huge, negative, zero, wrong types, freed objects) or an options table with
-- known and unknown names.  A call may succeed or raise; what it must not do
-- is crash the process, raise a non-string or multi-line message, or fail
-- inside a library with a raw Lua error ("attempt to index a nil value",
-- ...) that shows an argument was never checked.  Prints one line per
-- distinct bad message and "N calls: ok / errors / bad".
local R = math.random

local T = truck.new()
local RD = road.iso8608{class = "C", length = 60, seed = 2}
local FLAT = road.flat{length = 30, dx = 0.5}
local RES = simulate(T, FLAT, {speed = 36, duration = 0.3, warmup = 0, out_dt = 0.01})
-- files for road.load and r:save, made and removed by each run
local PROFILE, CRG, OUT
local function files(make)
  if not make then os.remove(PROFILE); os.remove(CRG); os.remove(OUT); return end
  PROFILE, CRG, OUT = os.tmpname(), os.tmpname(), os.tmpname()
  os.remove(CRG); CRG = CRG .. ".crg"
  local f = assert(io.open(PROFILE, "w"))
  f:write("Distance (m),a (mm),b (mm),c (mm)\n0,0,0,0\n0.5,1,2,3\n1,2,1,0\n1.5,1,0,-1\n")
  f:close()
  RD:save(CRG, {crg = "LRFI"})
end
local FREED = road.flat{length = 20}
getmetatable(FREED).__gc(FREED)

local pool = { 0, -1, 1, 0.5, 2, 10, 36, 72, 1e-3, 1e-9, 1e9, 1e300, -1e300, 0/0, math.huge, -math.huge,
  2^53, 3.7, -0.0, "x", "", "72", "C", "left", "rk4", "csv", true, false, {}, {1, 2}, {0.1, 0.2},
  function() end, T, RD, FREED, RES, "KT", "speed" }
local function val() return pool[R(#pool)] end

-- functions and the option names each knows (plus one unknown name)
local F = {
  { "truck.new", truck.new, { "M1", "KT2", "l10", "g", "vmu", "Kbs1", "fd1", "b1" } },
  { "truck:scale", function(o) return T:scale(o) end, { "KT", "K", "M", "m", "mu", "fd", "CT", "KT2" } },
  { "truck:set", function(o) local u = T:copy(); for k, v in pairs(type(o) == "table" and o or {}) do u[k] = v end; return u end, { "KT2", "M1", "l10", "l5" } },
  { "simulate", function(o, a) return simulate(T, a == nil and FLAT or a, o) end,
    { "speed", "duration", "distance", "warmup", "dt", "method", "rtol", "atol", "out_dt", "record" }, { speed = 36, duration = 0.3, warmup = 0 } },
  { "simulate_batch", function(o) return simulate_batch({ o }, { progress = false, workers = 2 }) end,
    { "truck", "road", "speed", "duration", "warmup", "dt", "record", "method" }, { truck = T, road = FLAT, speed = 36, duration = 0.3, warmup = 0, record = false } },
  { "road.iso8608", road.iso8608, { "class", "Gd0", "w", "length", "dx", "band", "seed", "tracks", "taper", "track_width" }, { length = 50 } },
  { "road.flat", road.flat, { "length", "dx" } },
  { "road.profile", road.profile, { "x", "h", "left", "right" } },
  { "road.bump", road.bump, { "height", "length", "at", "side", "shape", "dx", "total" } },
  { "road:slice", function(a, b) return RD:slice(a, b) end, {} },
  { "road:eval", function(a) return RD:eval(a) end, {} },
  { "road:psd", function(o) return RD:psd(o) end, { "track", "method", "segment", "overlap", "window", "bands" } },
  { "road:coherence", function(o) return RD:coherence(o) end, { "segment", "overlap", "window", "bands" } },
  { "road:classify", function(o) return RD:classify(o) end, { "band" } },
  { "road:iri", function(o) return RD:iri(o) end, { "segment" } },
  { "road.load", function(o, p) return road.load(type(p) == "string" and p or PROFILE, o) end,
    { "units", "xunits", "missing", "sep", "decimal", "columns", "channels", "dx", "reverse", "v", "max_step" } },
  { "road.load crg", function(o) return road.load(CRG, o) end, { "v", "units" } },
  { "road:save", function(o) return RD:save(OUT, o) end, { "format", "crg" } },
  { "road + x", function(a) return RD + a end, {} },
  { "result:series", function(a) return RES:series(a) end, {} },
  { "result.field", function(a) return RES[a] end, {} },
  { "report.table", function(a, b, c) return report.table(a, b, c) end, { "title", "digits" } },
  { "report.json", function(a) return report.json(a) end, {} },
  { "report.number", function(a) return report.number(a) end, {} },
  { "sweep.run", function(o) return sweep.run(o) end, { "speeds", "truck", "classes", "seeds", "road", "sim", "workers", "quiet", "progress" },
    { speeds = { 36 }, road = { length = 40 }, sim = { duration = 0.3, warmup = 0 }, progress = false } },
  { "plot.curves", function(o) if type(o) == "table" then o.print = false; o.file = nil end return plot.curves(o) end,
    { "curves", "rows", "x", "y", "by", "title", "xrange", "logx", "style", "size", "hlines" } },
}

local function opts(names, base)
  local o = {}
  if base and R(3) > 1 then for k, v in pairs(base) do o[k] = v end end
  for _ = 1, R(0, 4) do
    local k = R(8) == 1 and ("bogus" .. R(3)) or names[R(math.max(#names, 1))]
    if k then o[k] = val() end
  end
  return o
end

local raw = { "attempt to index", "attempt to call", "attempt to perform arithmetic", "attempt to compare",
  "attempt to concatenate", "attempt to get length", "bad argument #%d+ to 'fmt'", "bad argument #%d+ to 'format'",
  "bad argument #%d+ to 'write'", "stack overflow" }
local function run(N, seed)
  files(true)
  math.randomseed(seed)
  local seen, nok, nerr, bad = {}, 0, 0, {}
  for i = 1, N do
    local f = F[R(#F)]
    local args = {}
    local nargs = R(0, 3)
    for a = 1, nargs do args[a] = (a == 1 and #f[3] > 0 and R(3) > 1) and opts(f[3], f[4]) or val() end
    local ok, err = pcall(f[2], table.unpack(args, 1, nargs))
    if ok then nok = nok + 1
    else
      nerr = nerr + 1
      local why
      if type(err) ~= "string" then why = "non-string error (" .. type(err) .. ")"
      elseif err:find("\n") then why = "multi-line message"
      else for _, p in ipairs(raw) do if err:find(p) then why = "raw Lua error" break end end end
      if why then
        local key = f[1] .. ": " .. tostring(err):gsub("0x%x+", "0x"):gsub("%d+%.?%d*", "#")
        if not seen[key] then seen[key] = true; bad[#bad + 1] = string.format("%s: %s: %s", f[1], why, (tostring(err):gsub("\n", "\\n"))) end
      end
    end
    if i % 200 == 0 then collectgarbage() end
  end
  files(false)
  return nok, nerr, bad
end

if arg and arg[0] and arg[0]:find("api_fuzz%.lua$") then
  local N, seed = tonumber(arg[1]) or 3000, tonumber(arg[2]) or 1
  local nok, nerr, bad = run(N, seed)
  for _, b in ipairs(bad) do print("BAD " .. b) end
  -- and the session still works
  local res = simulate(truck.new(), road.flat{length = 30}, {speed = 36, duration = 0.3, warmup = 0, record = false})
  assert(res.samples == 301 and res.axles[1].dlc == 0)
  print(string.format("%d calls (seed %d): %d returned, %d raised, %d distinct bad messages", N, seed, nok, nerr, #bad))
  os.exit(#bad == 0 and 0 or 1)
end
return run
