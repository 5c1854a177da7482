-- test_badinput.lua — the hostile user: every entry point fed bad input.
-- Each case asserts the error message (the function's name, the argument or
-- option, what is allowed, the bad value) and then that the session survives:
-- the objects involved are unchanged and a normal call of the same family
-- still works.  Cases are rows of a table: {name, {pieces...}, f, survive}.
-- A piece is a plain substring of the message; a piece in a table {p} is a
-- Lua pattern.  survive defaults to the probe of the group.

local ncases = 0
local NODIR = tmpname("-missing-dir")     -- a directory that is never created

local function message_has(err, pieces)
  for _, p in ipairs(pieces) do
    local ok
    if type(p) == "table" then ok = err:find(p[1]) ~= nil else ok = err:find(p, 1, true) ~= nil end
    if not ok then
      return false, string.format("message '%s' lacks %s", err, type(p) == "table" and ("pattern " .. p[1]) or ("'" .. p .. "'"))
    end
  end
  return true
end

local function group(gname, probe, cases)
  for _, c in ipairs(cases) do
    ncases = ncases + 1
    test("badinput: " .. gname .. ": " .. c[1], function()
      local ok, err = pcall(c[3])
      check(not ok, "the call succeeded; expected an error with %s", table.concat(
        (function() local t = {} for _, p in ipairs(c[2]) do t[#t + 1] = type(p) == "table" and p[1] or p end return t end)(), " ... "))
      err = tostring(err)
      local good, why = message_has(err, c[2])
      check(good, "%s", why)
      check(not err:find("\n", 1, true), "the message spans lines: '%s'", err)
      ;(c[4] or probe)()
    end)
  end
end

-- probes: "the session survives" for each family -------------------------
local T = truck.new()
local KT2, L10 = T.KT2, T.l10

local function truck_ok()
  check(T.KT2 == KT2 and T.l10 == L10, "the truck changed: KT2 %s l10 %s", T.KT2, T.l10)
  local u = truck.new{KT2 = 2e6}
  check(u.KT2 == 2e6, "truck.new after the error: KT2 = %s", tostring(u.KT2))
  near(u:static().total, T:static().total, 1e-12, 0, "total static load")
end

local R = road.iso8608{class = "C", length = 100, seed = 3}
local RH = select(1, R:eval(37.3))

local function road_ok()
  check(R:eval(37.3) == RH, "the road changed")
  local a, b = road.iso8608{class = "B", length = 60, seed = 9}, road.iso8608{class = "B", length = 60, seed = 9}
  check(a:eval(31.7) == b:eval(31.7) and #a == 1201, "road.iso8608 after the error is not reproducible")
  check(road.flat{length = 30}:length() == 30, "road.flat after the error")
end

local FLAT = road.flat{length = 30, dx = 0.1}
local SIMO = {speed = 36, duration = 0.5, warmup = 0, out_dt = 0.01, record = false}

local function sim_ok()
  truck_ok()
  local res = simulate(T, FLAT, SIMO)
  check(res.samples == 51, "simulate after the error: %s samples, expected 51", tostring(res.samples))
  near(res.axles[2].dlc, 0, 0, 1e-9, "DLC on a flat road")
  near(res.axles[2].Fs, T:static().axles[2], 1e-9, 0, "Fs axle 2")
end

local function batch_ok()
  local rs = simulate_batch({{truck = T, road = FLAT, speed = 36, duration = 0.5, warmup = 0, record = false},
                             {truck = T, road = FLAT, speed = 54, duration = 0.5, warmup = 0, record = false}},
                            {workers = 2, progress = false})
  check(type(rs) == "table" and #rs == 2, "simulate_batch after the error returned %s", tostring(rs))
  near(rs[1].speed, 36, 1e-12, 0, "batch result speed")
  near(rs[2].axles[1].Fs, T:static().axles[1], 1e-9, 0, "batch Fs")
end

-- trucks ------------------------------------------------------------------
group("truck", truck_ok, {
  { "truck.new(5)", { "bad argument #1 to 'new'", "table expected, got number" }, function() return truck.new(5) end },
  { "unknown parameter", { "truck.new:", "unknown parameter 'M3'", "did you mean", "M1" }, function() return truck.new{M3 = 1} end },
  { "NaN parameter", { "truck.new:", "'M1'", "finite number", "nan" }, function() return truck.new{M1 = 0/0} end },
  { "infinite parameter", { "truck.new:", "'M1'", "finite number", "(got inf)" }, function() return truck.new{M1 = math.huge} end },
  { "string parameter", { "truck.new:", "'M1' must be a number (got string)" }, function() return truck.new{M1 = "x"} end },
  { "negative mass", { "truck.new:", "'M1' must be > 0 kg (got -1)" }, function() return truck.new{M1 = -1} end },
  { "zero inertia", { "truck.new:", "'Isx' must be > 0 kg m^2 (got 0)" }, function() return truck.new{Isx = 0} end },
  { "negative damping", { "truck.new:", "'C1' must be >= 0", "(got -1)" }, function() return truck.new{C1 = -1} end },
  { "statically impossible", { "truck.new:", "statically impossible", "static load", "is not > 0" }, function() return truck.new{l10 = 20} end },
  { "non-string key", { "truck.new:", "parameter names must be strings (got number)" }, function() return truck.new{[1] = 2} end },
  { "derived l5", { "truck.new:", "'l5' is derived", "not settable" }, function() return truck.new{l5 = 3} end },
  { "read unknown field", { "truck:", "unknown parameter or method 'KT6'", "did you mean KT1" }, function() return T.KT6 end },
  { "write NaN", { "truck:", "'KT2' must be a finite number" }, function() T.KT2 = 0/0 end },
  { "write string", { "truck:", "'KT2' must be a number (got string)" }, function() T.KT2 = "a" end },
  { "write nil", { "truck:", "'KT2' must be a number (got nil)" }, function() T.KT2 = nil end },
  { "write negative stiffness", { "truck:", "'KT2' must be > 0", "(got -1)" }, function() T.KT2 = -1 end },
  { "write impossible geometry", { "truck:", "statically impossible" }, function() T.l10 = 20 end },
  { "write unknown", { "truck:", "unknown parameter 'KT7'", "did you mean" }, function() T.KT7 = 1 end },
  { "scale without table", { "bad argument #1 to 'scale'", "table expected" }, function() return T:scale() end },
  { "scale unknown family", { "truck:scale:", "unknown family 'kt'", "did you mean KT" }, function() return T:scale{kt = 2} end },
  { "scale negative factor", { "truck:scale:", "factor 'KT' must be a finite number >= 0 (got -1)" }, function() return T:scale{KT = -1} end },
  { "scale NaN factor", { "truck:scale:", "factor 'KT'", "nan" }, function() return T:scale{KT = 0/0} end },
  { "scale huge factor", { "truck:scale:", "factor 'M'", "finite" }, function() return T:scale{M = 1e308} end },
  { "scale to zero mass", { "truck:scale:", "'M1' must be > 0 kg (got 0)" }, function() return T:scale{M = 0} end },
  { "scale string factor", { "truck:scale:", "factor 'KT' must be a number (got string)" }, function() return T:scale{KT = "2"} end },
  { "method on a non-truck", { "bad argument #1 to 'static'", "vrsh.truck expected, got number" }, function() return T.static(5) end },
  { "method on a road", { "vrsh.truck expected, got vrsh.road" }, function() return T.scale(R, {}) end },
})

-- roads -------------------------------------------------------------------
group("road", road_ok, {
  { "iso8608(5)", { "bad argument #1 to 'iso8608'", "table expected, got number" }, function() return road.iso8608(5) end },
  { "iso8608 class Z", { "road.iso8608:", "option 'class' must be one of 'A' .. 'H' (got Z)" }, function() return road.iso8608{class = "Z"} end },
  { "iso8608 misspelt option", { "road.iso8608:", "unknown option 'lenght'", "did you mean 'length'?" }, function() return road.iso8608{lenght = 100} end },
  { "iso8608 negative length", { "road.iso8608:", "option 'length' must be > 0", "(got -1)" }, function() return road.iso8608{length = -1} end },
  { "iso8608 NaN length", { "road.iso8608:", "option 'length' must be > 0", "nan" }, function() return road.iso8608{length = 0/0} end },
  { "iso8608 absurd length", { "road.iso8608:", "'length'", "<= 1e+07 m", "(got 1e+12)" }, function() return road.iso8608{length = 1e12} end },
  { "iso8608 zero dx", { "road.iso8608:", "option 'dx' must be > 0", "(got 0)" }, function() return road.iso8608{dx = 0} end },
  { "iso8608 fractional seed", { "road.iso8608:", "option 'seed' must be an integer (got 1.5)" }, function() return road.iso8608{seed = 1.5} end },
  { "iso8608 zero seed", { "road.iso8608:", "option 'seed' must be between 1 and" }, function() return road.iso8608{seed = 0} end },
  { "iso8608 zero waviness", { "road.iso8608:", "option 'w' must be > 0", "(got 0)" }, function() return road.iso8608{w = 0} end },
  { "iso8608 negative Gd0", { "road.iso8608:", "option 'Gd0' must be > 0", "(got -1)" }, function() return road.iso8608{Gd0 = -1} end },
  { "iso8608 reversed band", { "road.iso8608:", "'band' must be {nmin, nmax} with 0 < nmin < nmax (got {2, 1})" }, function() return road.iso8608{band = {2, 1}} end },
  { "iso8608 band past Nyquist", { "road.iso8608:", "band reaches 100 cycle/m", "Nyquist" }, function() return road.iso8608{band = {1, 100}} end },
  { "iso8608 bad tracks", { "road.iso8608:", "option 'tracks' must be", "(got 'foo')" }, function() return road.iso8608{tracks = "foo"} end },
  { "iso8608 negative taper", { "road.iso8608:", "option 'taper' must be between 0", "(got -1)" }, function() return road.iso8608{taper = -1} end },
  { "iso8608 ammon unknown", { "road.iso8608:", "unknown option 'x'" }, function() return road.iso8608{tracks = "ammon", ammon = {x = 1}} end },
  { "flat(5)", { "bad argument #1 to 'flat'", "table expected, got number" }, function() return road.flat(5) end },
  { "flat negative length", { "road.flat:", "option 'length' must be > 0", "(got -1)" }, function() return road.flat{length = -1} end },
  { "flat misspelt option", { "road.flat:", "unknown option 'lenth'", "did you mean 'length'?" }, function() return road.flat{lenth = 1} end },
  { "profile without x", { "road.profile:", "option 'x' (positions, m) is required" }, function() return road.profile{} end },
  { "profile without heights", { "road.profile:", "'left' and 'right' (or 'h') are required" }, function() return road.profile{x = {0, 1}} end },
  { "profile length mismatch", { "road.profile:", "must have the same length (got 3, 2, 2)" }, function() return road.profile{x = {0, 1, 2}, h = {0, 1}} end },
  { "profile x decreasing", { "road.profile:", "x[3]: x is not increasing (0.5 after 1)" }, function() return road.profile{x = {0, 1, 0.5}, h = {0, 1, 2}} end },
  { "profile string height", { "road.profile:", "h[2] must be a number (got string)" }, function() return road.profile{x = {0, 1}, h = {0, "a"}} end },
  { "profile NaN height", { "road.profile:", "h[2] is not finite" }, function() return road.profile{x = {0, 1}, h = {0, 0/0}} end },
  { "profile one sample", { "road.profile:", "at least 2 samples (got 1)" }, function() return road.profile{x = {0}, h = {0}} end },
  { "profile h and left", { "road.profile:", "give either 'h' or 'left' and 'right', not both" }, function() return road.profile{x = {0, 1}, h = {0, 1}, left = {0, 1}, right = {0, 1}} end },
  { "profile absurd height", { "road.profile:", "height out of range" }, function() return road.profile{x = {0, 1}, h = {0, 1e300}} end },
  { "bump without height", { "road.bump:", "option 'height' (m, negative for a pothole) is required" }, function() return road.bump{} end },
  { "bump bad side", { "road.bump:", "option 'side' must be 'left', 'right' or 'both' (got 'up')" }, function() return road.bump{height = 0.1, side = "up"} end },
  { "bump bad shape", { "road.bump:", "option 'shape' must be 'cosine', 'step' or 'ramp' (got 'sq')" }, function() return road.bump{height = 0.1, shape = "sq"} end },
  { "bump total too short", { "road.bump:", "'total' must be at least at + length + dx", "(got 1)" }, function() return road.bump{height = 0.1, total = 1} end },
  { "bump step at 0", { "road.bump:", "a step needs 'at' >= dx" }, function() return road.bump{height = 0.1, shape = "step", at = 0} end },
  { "road + number", { "vrsh.road expected, got number" }, function() return R + 1 end },
  { "road + road too fine and long", { "road + road:", "too many samples" },
    function() return road.flat{length = 1e6, dx = 1} + road.flat{length = 20, dx = 1e-3} end },
  { "road + truck", { "vrsh.road expected, got vrsh.truck" }, function() return R + T end },
  { "slice reversed", { "road:slice:", "need 0 <= x0 < x1 <= 100 m", "(got 50, 10)" }, function() return R:slice(50, 10) end },
  { "slice NaN", { "road:slice:", "need 0 <= x0 < x1", "nan" }, function() return R:slice(0/0) end },
  { "slice without argument", { "bad argument #1 to 'slice'", "number expected, got no value" }, function() return R:slice() end },
  { "eval at NaN", { "bad argument #1 to 'eval'", "not nan" }, function() return R:eval(0/0) end },
  { "psd bad track", { "road:psd:", "option 'track' must be 'left', 'right' or 'both' (got 'mid')" }, function() return R:psd{track = "mid"} end },
  { "psd negative segment", { "road:psd:", "option 'segment' must be between", "(got -1)" }, function() return R:psd{segment = -1} end },
  { "psd overlap 1", { "road:psd:", "option 'overlap' must be between 0 and 0.95 (got 1)" }, function() return R:psd{overlap = 1} end },
  { "psd bad window", { "road:psd:", "option 'window' must be 'hann', 'hamming' or 'rect' (got 'box')" }, function() return R:psd{window = "box"} end },
  { "psd misspelt option", { "road:psd:", "unknown option 'trak'", "did you mean 'track'?" }, function() return R:psd{trak = "left"} end },
  { "coherence overlap 2", { "road:coherence:", "option 'overlap' must be between 0 and 0.95 (got 2)" }, function() return R:coherence{overlap = 2} end },
  { "classify short road", { "road:classify:", "too short to classify" }, function() return road.iso8608{length = 5}:classify() end },
  { "classify flat road", { "road:classify:", "no power in 0.011 .. 2.83 cycle/m" }, function() return road.flat{length = 1000}:classify() end },
  { "classify reversed band", { "road:classify:", "option 'band' must be {nmin, nmax}" }, function() return R:classify{band = {10, 1}} end },
  { "iri short road", { "road:iri:", "IRI needs at least 11 m", "(road is 5 m)" }, function() return road.flat{length = 5}:iri() end },
  { "save bad format", { "road:save:", "option 'format' must be 'csv', 'erd' or 'crg' (got 'xls')" }, function() return R:save(tmpname(".csv"), {format = "xls"}) end },
  { "save misspelt option", { "road:save:", "unknown option 'fmat'", "did you mean 'format'?" }, function() return R:save(tmpname(".csv"), {fmat = "csv"}) end },
})

-- simulate ----------------------------------------------------------------
local E = road.iso8608{class = "E", length = 200, seed = 1}
local function sim(o) return function() return simulate(T, FLAT, o) end end

group("simulate", sim_ok, {
  { "no arguments", { "bad argument #1 to 'simulate'", "vrsh.truck expected, got no value" }, function() return simulate() end },
  { "truck and road swapped", { "bad argument #1 to 'simulate'", "vrsh.truck expected, got vrsh.road" }, function() return simulate(FLAT, T, {speed = 50}) end },
  { "no options", { "simulate:", "argument 3 must be the options table", "(got no value)" }, function() return simulate(T, FLAT) end },
  { "options not a table", { "simulate:", "argument 3 must be the options table", "(got number)" }, function() return simulate(T, FLAT, 5) end },
  { "speed missing", { "simulate:", "option 'speed' (km/h) is required" }, sim{} },
  { "negative speed", { "simulate:", "option 'speed' must be > 0 km/h (got -5)" }, sim{speed = -5} },
  { "zero speed", { "simulate:", "option 'speed' must be > 0 km/h (got 0)" }, sim{speed = 0} },
  { "NaN speed", { "simulate:", "option 'speed' must be > 0 km/h", "nan" }, sim{speed = 0/0} },
  { "absurd speed", { "simulate:", "option 'speed' must be <= 300 km/h (got 1000)" }, sim{speed = 1000} },
  { "infinite speed", { "simulate:", "option 'speed' must be <= 300 km/h (got inf)" }, sim{speed = math.huge} },
  { "string speed", { "simulate:", "option 'speed' must be a number (got string)" }, sim{speed = "72"} },
  { "misspelt option", { "simulate:", "unknown option 'sped'", "did you mean speed?" }, sim{sped = 72} },
  { "non-string option name", { "simulate:", "option names must be strings (got number)" }, sim{speed = 72, [1] = 2} },
  { "zero dt", { "simulate:", "option 'dt' must be > 0 s (got 0)" }, sim{speed = 72, dt = 0} },
  { "NaN dt", { "simulate:", "option 'dt' must be > 0 s", "nan" }, sim{speed = 72, dt = 0/0} },
  { "dt so small it would never end", { "simulate:", "option 'dt'", "1e9 RK4 steps", "(got 1e-12)" }, sim{speed = 72, dt = 1e-12, warmup = 0} },
  { "unknown method", { "simulate:", "option 'method' must be 'rk4', 'rkf45', 'rkck' or 'rk8pd' (got 'rk5'" }, sim{speed = 72, method = "rk5"} },
  { "warm-up longer than the run", { "simulate:", "the warm-up (100 s) is not shorter than the run" }, sim{speed = 72, warmup = 100} },
  { "negative warm-up", { "simulate:", "option 'warmup' must be >= 0 s (got -1)" }, sim{speed = 72, warmup = -1} },
  { "duration and distance", { "simulate:", "give option 'duration' or 'distance', not both" }, sim{speed = 72, duration = 1, distance = 2} },
  { "infinite duration", { "simulate:", "option 'duration' must be > 0 s (got inf)" }, sim{speed = 72, duration = math.huge} },
  { "NaN distance", { "simulate:", "option 'distance' must be > 0 m", "nan" }, sim{speed = 72, distance = 0/0} },
  { "zero out_dt", { "simulate:", "option 'out_dt' must be > 0 s (got 0)" }, sim{speed = 72, out_dt = 0} },
  { "out_dt giving billions of samples", { "simulate:", "option 'out_dt'", { "over [14]e9 samples" } }, sim{speed = 72, out_dt = 1e-9, warmup = 0} },
  { "out_dt past the run", { "simulate:", "no sample between the warm-up", "out_dt 100 s" }, sim{speed = 72, out_dt = 100, warmup = 1} },
  { "rtol out of range", { "simulate:", "option 'rtol' must be in (0, 1) (got 2)" }, sim{speed = 72, method = "rkf45", rtol = 2} },
  { "negative atol", { "simulate:", "option 'atol' must be >= 0 (got -1)" }, sim{speed = 72, method = "rkf45", atol = -1} },
  { "record not a boolean", { "simulate:", "option 'record' must be a boolean (got string)" }, sim{speed = 72, record = "yes"} },
  { "flat run without an end", { "simulate:", "a flat run needs option 'duration' or 'distance'" }, function() return simulate(T, nil, {speed = 72}) end },
  { "road shorter than the truck", { "simulate:", "the road (10 m) is shorter than the truck (14.548 m" }, function() return simulate(T, road.flat{length = 10}, {speed = 72}) end },
  { "rk4 step past the stability limit", { "simulate:", "option 'dt' must be <= 0.001778 s for rk4", "(got 0.05)", "adaptive method" },
    function() return simulate(T, E, {speed = 72, dt = 0.05, record = false}) end },
  { "tolerance that cannot be met", { "simulate:", "the rkf45 stepper failed at t = ", "rtol 1e-15" },
    function() return simulate(T, E, {speed = 72, method = "rkf45", rtol = 1e-15, atol = 0, duration = 1, warmup = 0, record = false}) end },
})

-- results -----------------------------------------------------------------
local RES = simulate(T, FLAT, {speed = 36, duration = 0.5, warmup = 0, out_dt = 0.01})
local NOREC = simulate(T, FLAT, SIMO)
local function res_ok()
  check(#RES:series("F2L") == 51, "series after the error")
  check(RES.wheels[3].name == "2L", "wheels after the error")
  sim_ok()
end
local nofile = tmpname(".csv")
group("result", res_ok, {
  { "unknown field", { "result: unknown field 'foo'" }, function() return RES.foo end },
  { "write a field", { "result: fields are read-only", "'wheels'" }, function() RES.wheels = 1 end },
  { "series misspelt", { "result:series:", "unknown column 'f2l'", "did you mean F2L" }, function() return RES:series("f2l") end },
  { "series without argument", { "bad argument #1 to 'series'", "string expected" }, function() return RES:series() end },
  { "series without record", { "result:series:", "nothing was recorded (simulate with record = true)" }, function() return NOREC:series("F1L") end },
  { "csv without record", { "result:csv:", "nothing was recorded" }, function() return NOREC:csv(nofile) end,
    function() check(not io.open(nofile), "a file was left at %s", nofile); res_ok() end },
  { "csv into a missing directory", { "result:csv:", "cannot create a file next to", NODIR .. "/x.csv", "No such file or directory" },
    function() return RES:csv(NODIR .. "/x.csv") end },
})

-- batches, sweeps, reports, plots ----------------------------------------
local boom = road.flat{length = 2000, dx = 1}
group("batch", batch_ok, {
  { "simulate_batch(5)", { "bad argument #1 to 'simulate_batch'", "table expected, got number" }, function() return simulate_batch(5) end },
  { "job not a table", { "simulate_batch:", "job 1 must be a table", "(got number)" }, function() return simulate_batch({5}) end },
  { "job without truck", { "simulate_batch:", "job 1: 'truck' must be a truck (got nil)" }, function() return simulate_batch({{road = FLAT, speed = 50}}) end },
  { "lowest failing job is named", { "simulate_batch:", "job 2: option 'speed' must be > 0 km/h (got -5)" },
    function() return simulate_batch({{truck = T, road = FLAT, speed = 50, duration = 0.1, warmup = 0}, {truck = T, road = FLAT, speed = -5}, {truck = T, road = FLAT, speed = -6}}) end },
  { "job option misspelt", { "simulate_batch:", "job 1: unknown option 'sped'", "did you mean speed?" }, function() return simulate_batch({{truck = T, road = FLAT, sped = 50}}) end },
  { "zero workers", { "simulate_batch:", "option 'workers' must be an integer in 1..1024 (got 0)" }, function() return simulate_batch({{truck = T, road = FLAT, speed = 50}}, {workers = 0}) end },
  { "option misspelt", { "simulate_batch:", "unknown option 'wrkers'", "workers" }, function() return simulate_batch({{truck = T, road = FLAT, speed = 50}}, {wrkers = 2}) end },
  { "progress not a function", { "simulate_batch:", "option 'progress' must be a function", "(got number)" }, function() return simulate_batch({{truck = T, road = FLAT, speed = 50}}, {progress = 5}) end },
  { "progress callback raises", { "boom in progress" },
    function() return simulate_batch({{truck = T, road = boom, speed = 20, record = false}, {truck = T, road = boom, speed = 30, record = false}},
                                     {workers = 2, progress = function() error("boom in progress", 0) end}) end },
  { "a job's rk4 step is unstable", { "simulate_batch:", "job 1: option 'dt' must be <= 0.001778 s" },
    function() return simulate_batch({{truck = T, road = E, speed = 72, dt = 0.05, record = false}}, {progress = false}) end },
  { "sweep.run()", { "sweep.run:", "argument must be a table of options (got nil)" }, function() return sweep.run() end },
  { "sweep without speeds", { "sweep.run:", "option 'speeds' (km/h) is required" }, function() return sweep.run{} end },
  { "sweep misspelt option", { "sweep.run:", "unknown option 'spedes'", "did you mean 'speeds'?" }, function() return sweep.run{spedes = {50}} end },
  { "sweep negative speed", { "sweep.run:", "option 'speeds'[1] must be a finite positive number (got -1)" }, function() return sweep.run{speeds = {-1}} end },
  { "sweep empty speeds", { "sweep.run:", "option 'speeds' must be a non-empty list" }, function() return sweep.run{speeds = {}} end },
  { "sweep bad class", { "sweep.run:", "option 'class' must be one of 'A' .. 'H' (got Z)" }, function() return sweep.run{speeds = {50}, classes = {"Z"}} end },
  { "sweep zero seeds", { "sweep.run:", "option 'seeds' must be >= 1 (got 0)" }, function() return sweep.run{speeds = {50}, seeds = 0} end },
  { "sweep unknown family", { "sweep.run:", "unknown family 'kt'", "did you mean KT" }, function() return sweep.run{speeds = {50}, multipliers = {kt = {1}}, road = {length = 100}} end },
  { "sweep bad road entry", { "sweep.run:", "option 'roads'[1] must be a road", "(got number)" }, function() return sweep.run{speeds = {50}, roads = {5}} end },
  { "safe_speed reversed range", { "sweep.safe_speed:", "option 'range' must be {lo, hi} in km/h with 0 < lo < hi" }, function() return sweep.safe_speed{range = {120, 10}} end },
  { "safe_speed zero tol", { "sweep.safe_speed:", "option 'tol' must be > 0 km/h (got 0)" }, function() return sweep.safe_speed{tol = 0} end },
  { "safe_speed unknown limit", { "sweep.safe_speed:", "unknown limit 'foo'" }, function() return sweep.safe_speed{limits = {foo = 1}} end },
  { "report.table(5)", { "report.table:", "argument 'rows' must be a list of rows (got number)" }, function() return report.table(5) end },
  { "report.table digits", { "report.table:", "option 'digits' must be an integer in 1..17 (got -1)" }, function() return report.table({{a = 1}}, nil, {digits = -1}) end },
  { "report.json cycle", { "report.json:", "cycle at value.b.a" }, function() local a = {}; a.b = {a = a}; return report.json(a) end },
  { "report.json function", { "report.json:", "cannot encode a function at value.f" }, function() return report.json({f = print}) end },
  { "report.csv missing directory", { "report.csv:", "cannot write '" .. NODIR .. "/x.csv'" }, function() return report.csv({{a = 1}}, NODIR .. "/x.csv") end },
  { "plot.curves without data", { "plot.curves:", "option 'curves'", "or 'rows' is required" }, function() return plot.curves{} end },
  { "plot.curves misspelt option", { "plot.curves:", "unknown option 'curvs'", "did you mean 'curves'?" }, function() return plot.curves{curvs = {}} end },
  { "plot.curves bad file type", { "plot.curves:", "option 'file' must end in .png or .svg (got '/tmp/x.jpg')" }, function() return plot.curves{curves = {{x = {1, 2}, y = {1, 2}}}, file = "/tmp/x.jpg"} end },
  { "plot.curves x and y differ", { "plot.curves:", "curve 1: x has 2 values but y has 1" }, function() return plot.curves{curves = {{x = {1, 2}, y = {1}}}, print = false} end },
})

-- files -------------------------------------------------------------------
local function file(content)
  local p = tmpname(".csv")
  local f = assert(io.open(p, "wb")); f:write(content); f:close()
  return p
end
local GOOD = file("x,left,right\n0,0,0\n0.5,0.001,0.002\n1,0.002,0.001\n1.5,0,0\n")
local function file_ok()
  local r = road.load(GOOD)
  check(#r == 4 and r:length() == 1.5, "road.load after the error: %d samples, %s m", #r, r:length())
  local _, hr = r:eval(1)
  check(math.abs(hr - 0.001) < 1e-15, "right track at x = 1: %s", hr)
end
local function lf(content, opts) local p = file(content); return function() return road.load(p, opts) end end
local function at(line) return { { "road%.load: [^:]+%.csv:" .. line .. ": " } } end
local function with(t, ...) for _, v in ipairs{...} do t[#t + 1] = v end return t end
local dir = tmpname("-dir"); os.execute("mkdir -p '" .. dir .. "'")

group("files", file_ok, {
  { "missing file", { "road.load:", "cannot open " .. NODIR .. "/p.csv: No such file or directory" }, function() return road.load(NODIR .. "/p.csv") end },
  { "empty file", with(at(1), "no data (empty file)"), lf("") },
  { "header only", with(at(1), "no data"), lf("x,h\n") },
  { "one sample", with(at(2), "only one sample"), lf("x,h\n0,0\n") },
  { "non-numeric cell", with(at(3), "column 2 is not a finite number ('abc')"), lf("x,h\n0,0\n1,abc\n") },
  { "NaN cell", with(at(3), "column 2 is not a finite number ('nan')"), lf("x,h\n0,0\n1,nan\n") },
  { "infinite cell", with(at(1), "column 3 is not a finite number ('inf')"), lf("0,0,inf\n") },
  { "empty cell", with(at(3), "empty cell in column 2"), lf("x,h\n0,0\n1,\n") },
  { "missing column", with(at(3), "expected 3 columns like the first data line, got 2"), lf("0,0,0\n1,1,1\n2,2\n") },
  { "extra columns", with(at(1), "expected 2 columns (x,h) or 3 (x,left,right), got more than 3"), lf("0,0,0,0\n") },
  { "single column", with(at(2), "got 1"), lf("# heights only\n0.001\n") },
  { "x not increasing", with(at(4), "x is not increasing (1 after 1)"), lf("x,h\n0,0\n1,1\n1,2\n") },
  { "x decreasing after a comment", with(at(5), "x is not increasing (0.5 after 2)"), lf("x,h\n0,0\n# a comment\n2,1\n0.5,2\n") },
  { "binary garbage", { { "road%.load: [^:]+%.csv:%d+: " } }, lf("\0\1\2\255\254 binary\n\127ELF\3\4\n") },
  { "NUL byte in a line", with(at(3), "NUL byte"), lf("x,h\n0,0\n1,0\0garbage\n2,1\n") },
  { "gap in x", { "road.load:", "gaps in x" }, lf("0 0\n1e-3 0\n2e-3 0\n3e-3 0\n1e6 0\n") },
  { "absurd heights", { "road.load:", "height out of range" }, lf("0,0\n1,1e300\n2,0\n") },
  { "ERD count short", { { "road%.load: [^:]+%.csv:%d+: " }, "ERD line 2 announces 3 samples of 2 channels, the file has 2" },
    lf("ERDFILEV2.00\n2, 3, 1, 1, 1, 0.5, 0\nEND\n0 0\n1 1\n") },
  { "ERD count long", with(at(6), "more samples than the 2 of line 2"), lf("ERDFILEV2.00\n2, 2, 1, 1, 1, 0.5, 0\nEND\n0 0\n1 1\n2 2\n") },
  { "ERD no END", { "road.load:", "ERD header has no END line" }, lf("ERDFILEV2.00\n2, 2, 1, 1, 1, 0.5, 0\n0 0\n1 1\n") },
  { "ERD three channels", with(at(2), "3 channels; vrsh reads 1 (both tracks) or 2 (left, right)"), lf("ERDFILEV2.00\n3, 2, 1, 1, 1, 0.5, 0\nEND\n") },
  { "ERD absurd sample count", with(at(2), "sample count must be an integer >= 2"), lf("ERDFILEV2.00\n2, -1e308, 1, 1, 0.5, 0\nEND\n") },
  { "ERD absurd spacing", { "road.load:", "the road would be", "at most 1e+09 m" }, lf("ERDFILEV2.00\n2, 2, 1, 1, 1, 1e308, 0\nEND\n0 0\n1 1\n") },
  { "ERD zero spacing", with(at(2), "sample spacing (field 6) must be > 0 (got 0)"), lf("ERDFILEV2.00\n2, 2, 1, 1, 1, 0, 0\nEND\n0 0\n1 1\n") },
  { "ERD short line 2", with(at(2), "ERD line 2 needs at least 6 numeric fields"), lf("ERDFILEV2.00\n2, 2, 1\nEND\n") },
  { "ERD unknown unit", with(at(3), "unknown unit 'furlong' in UNITSNAM"), lf("ERDFILEV2.00\n2, 2, 1, 1, 1, 0.5, 0\nUNITSNAM furlong\nEND\n0 0\n1 1\n") },
  { "ERD bad sample", with(at(5), "'x1' is not a finite number"), lf("ERDFILEV2.00\n2, 2, 1, 1, 1, 0.5, 0\nEND\n0 0\nx1 1\n") },
  { "ERD only line 1", { { "road%.load: [^:]+%.csv:1: " }, "ERD file ends after its first line" }, lf("ERDFILEV2.00\n") },
  { "a directory", { "road.load:", "Is a directory" }, function() return road.load(dir) end },
  { "unknown units", { "road.load:", "option 'units' must be 'm', 'cm', 'mm', 'um', 'in' or 'ft' (got furlong)" }, function() return road.load(GOOD, {units = "furlong"}) end },
  { "misspelt option", { "road.load:", "unknown option 'unit'", "did you mean 'units'?" }, function() return road.load(GOOD, {unit = "mm"}) end },
  { "save into a missing directory", { "road:save:", "cannot create a file next to " .. NODIR .. "/r.csv" }, function() return R:save(NODIR .. "/r.csv") end },
  { "save onto a directory", { "road:save:", "cannot write " .. dir }, function() return R:save(dir) end,
    function() local f = io.open(dir .. "/."); check(f ~= nil, "the directory is gone"); if f then f:close() end; file_ok() end },
})

-- documented acceptances: CRLF, BOM, separators, comments, units -----------
test("badinput: files: CRLF + BOM + semicolons + comments + mm load the right numbers", function()
  local p = file("\239\187\191x;left;right\r\n# measured\r\n0;0;0\r\n0.5;1.5;-2 # mm\r\n1.0;3;4\r\n")
  local r = road.load(p, {units = "mm"})
  check(#r == 3, "%d samples", #r)
  local hl, hr = r:eval(0.5)
  near(hl, 1.5e-3, 1e-12, 0, "left at 0.5 m"); near(hr, -2e-3, 1e-12, 0, "right at 0.5 m")
end)

test("badinput: files: ERD with 1 channel, values spread over lines, UNITSNAM mm", function()
  local p = file("ERDFILEV2.00\n1, 4, 1, 1, 1, 0.25, 0\nTITLE t\nUNITSNAM mm\nEND\n0 1\n2\n3\n")
  local r = road.load(p)
  check(#r == 4, "%d samples", #r); near(r:length(), 0.75, 1e-12, 0, "length")
  local hl, hr = r:eval(0.5)
  near(hl, 2e-3, 1e-12, 0, "left at 0.5 m"); check(hl == hr, "one channel gives identical tracks")
end)

test("badinput: batch: a progress callback that edits the truck and the jobs, collects garbage and runs a nested batch does not disturb it", function()
  local t = truck.new()
  local r = road.iso8608{class = "C", length = 150, seed = 4}
  local jobs = {}
  for k = 1, 4 do jobs[k] = {truck = t, road = r, speed = 40 + 10 * k, record = false} end
  local base = simulate_batch(jobs, {workers = 2, progress = false})
  local calls, nested = 0, 0
  local rs = simulate_batch(jobs, {workers = 3, progress = function()
    calls = calls + 1
    t.KT2 = 1e6 + calls
    jobs[1] = nil
    collectgarbage()
    simulate(t, r, {speed = 30, duration = 0.2, warmup = 0, record = false})
    if nested == 0 then
      nested = #simulate_batch({{truck = t, road = r, speed = 20, duration = 0.2, warmup = 0, record = false}}, {workers = 2, progress = false})
    end
  end})
  check(calls >= 1 and nested == 1, "callbacks %d, nested batch results %d", calls, nested)
  for i = 1, 4 do
    check(rs[i].axles[2].dlc == base[i].axles[2].dlc, "job %d: DLC %.17g, undisturbed %.17g", i, rs[i].axles[2].dlc, base[i].axles[2].dlc)
  end
end)

test("badinput: plot: a line break in a title is text, not a gnuplot command", function()
  if not os.execute("command -v gnuplot >/dev/null 2>&1") then print("# no gnuplot: skipped"); return end
  local marker = tmpname(".pwned")
  local txt = plot.curves{curves = {{x = {1, 2}, y = {1, 2}, title = 'a\nsystem "touch ' .. marker .. '"\n#'}},
                          title = "t'\rsystem 'touch " .. marker .. "'", xlabel = "x\n", print = false}
  check(type(txt) == "string" and #txt > 0, "no text plot")
  check(io.open(marker) == nil, "the title ran a gnuplot command (%s exists)", marker)
end)

-- the whole session survived: the globals are intact ---------------------
test("badinput: " .. ncases .. " cases, and the globals are intact", function()
  check(ncases >= 60, "only %d bad-input cases", ncases)
  for _, name in ipairs{"truck", "road", "simulate", "simulate_batch", "sweep", "report", "plot"} do
    check(_G[name] ~= nil, "global %s is gone", name)
  end
  sim_ok(); road_ok(); batch_ok(); file_ok()
end)
