-- test_sweep.lua — sweeps, seed averaging, the safe-speed bisection and the
-- progress bar (lua/sweep.lua, lua/progress.lua, simulate_batch).
-- Part 1 replaces truck/road/simulate_batch by an analytic stand-in whose
-- factors are known in closed form, so the bookkeeping (cartesian product,
-- means, standard deviations, worst axle, bisection) is checked exactly.
-- Part 2 runs the real model on tiny roads and checks the sweep against
-- direct simulate() calls.
local sweep = require "vrsh.sweep"
local progress = require "vrsh.progress"

local real = { simulate_batch = simulate_batch, road = road, truck = truck, vrsh = rawget(_G, "vrsh") }
local LEVEL = { A = 1, B = 2, C = 4, D = 8, E = 16 }

-- stand-in: dlc of axle a = LEVEL * (1 + seed/10) * KT * v/1000 * (1 + a/10)
-- class "N": not monotonic in speed, safe below 40 km/h and between 70 and 90 km/h;
-- class "M": safe everywhere but in a band 40 <= v < 50 km/h
local function mock_dlc(class, seed, kt, v, a)
  if class == "N" then return (v < 40 or (v > 70 and v < 90)) and 0.1 or 0.5 end
  if class == "M" then return (v >= 40 and v < 50) and 0.5 or 0.1 end
  return LEVEL[class] * (1 + seed / 10) * kt * v / 1000 * (1 + a / 10)
end
local calls
local function with_mocks(fn)
  calls = { jobs = {}, batches = 0, progress = 0 }
  local T = {}; T.__index = T
  function T.scale(self, m)
    local c = setmetatable({ KT = self.KT }, T)
    for k, f in pairs(m) do
      if k ~= "KT" then error("truck:scale: unknown family '" .. k .. "'") end
      c.KT = c.KT * f
    end
    return c
  end
  truck = { new = function() return setmetatable({ KT = 1 }, T) end }
  road = { iso8608 = function(o) return { class = o.class, seed = o.seed, length = o.length } end }
  simulate_batch = function(jobs, opts)
    calls.batches = calls.batches + 1
    local out = {}
    for i, j in ipairs(jobs) do
      calls.jobs[#calls.jobs + 1] = string.format("%s/%d/%g/%g/%s", j.road.class, j.road.seed, j.truck.KT, j.speed,
        tostring(j.record))
      local axles, wheels = {}, {}
      for a = 1, 5 do
        local dlc = mock_dlc(j.road.class, j.road.seed, j.truck.KT, j.speed, a)
        axles[a] = { Fs = 1000 * a, dlc = dlc, kdmin = 1 - 1.9 * dlc, kdmax = 1 + 1.64 * dlc, kdmax_peak = 1 + 2 * dlc,
                     nu = 1 + 6 * dlc ^ 2 + 3 * dlc ^ 4, kd_p05 = 1 - 1.6 * dlc, kd_p95 = 1 + 1.6 * dlc, liftoff = 0 }
      end
      for w = 1, 10 do wheels[w] = axles[(w + 1) // 2] end
      local susp = {}
      for k = 1, 6 do susp[k] = { bumpstop = 0, max_compression = 0.001 * k * j.road.seed } end
      out[i] = { axles = axles, suspension = susp, wheels = wheels }
      if type(opts.progress) == "function" then calls.progress = calls.progress + 1; opts.progress(i, #jobs, 0.5 * i) end
    end
    return out
  end
  local ok, err = pcall(fn)
  simulate_batch, road, truck = real.simulate_batch, real.road, real.truck
  if not ok then error(err, 0) end
end

local function sd3(a, b, c) local m = (a + b + c) / 3; return math.sqrt(((a - m) ^ 2 + (b - m) ^ 2 + (c - m) ^ 2) / 2) end

test("sweep.run: cartesian product, seed means and standard deviations", function()
  with_mocks(function()
    local rows = sweep.run { multipliers = { KT = { 1, 2 } }, classes = { "B", "D" }, seeds = 3, speeds = { 36, 72 },
                             road = { length = 200 }, progress = function() end }
    check(#rows == 2 * 2 * 2, "%d rows", #rows)
    check(#calls.jobs == 2 * 2 * 2 * 3 and calls.batches == 1, "%d jobs in %d batches", #calls.jobs, calls.batches)
    local seen = {}
    for _, j in ipairs(calls.jobs) do check(not seen[j], "job %s twice", j); seen[j] = true end
    for _, c in ipairs { "B", "D" } do for s = 1, 3 do for _, kt in ipairs { 1, 2 } do for _, v in ipairs { 36, 72 } do
      local key = string.format("%s/%d/%g/%g/false", c, s, kt, v)
      check(seen[key], "job %s missing (record must default to false)", key)
    end end end end
    for _, r in ipairs(rows) do
      check(r.family == "KT" and r.seeds == 3, "family/seeds")
      for a = 1, 5 do
        local x1, x2, x3 = mock_dlc(r.class, 1, r.multiplier, r.speed, a), mock_dlc(r.class, 2, r.multiplier, r.speed, a),
                           mock_dlc(r.class, 3, r.multiplier, r.speed, a)
        near(r["dlc" .. a], (x1 + x2 + x3) / 3, 1e-14, 0, "dlc" .. a)
        near(r["dlc" .. a .. "_sd"], sd3(x1, x2, x3), 1e-12, 0, "dlc" .. a .. "_sd")
        near(r["kdmin" .. a], 1 - 1.9 * (x1 + x2 + x3) / 3, 1e-14, 0, "kdmin" .. a)
        near(r["kdmin" .. a .. "_sd"], 1.9 * sd3(x1, x2, x3), 1e-12, 0, "kdmin sd")
        check(r["Fs" .. a] == 1000 * a, "Fs%d", a)
      end
      -- worst over axles: the largest dlc, the smallest kdmin, both on axle 5
      check(r.dlc == r.dlc5 and r.dlc_axle == 5 and r.kdmin == r.kdmin5 and r.kdmin_axle == 5, "worst axle")
      near(r.max_compression, 0.006 * 2, 1e-14, 0, "max_compression: worst side, mean of seeds")
    end
    -- rows are in the order multipliers, classes, speeds
    check(rows[1].multiplier == 1 and rows[1].class == "B" and rows[1].speed == 36 and rows[2].speed == 72
          and rows[3].class == "D" and rows[5].multiplier == 2, "row order")
    check(rows.columns[1] == "family" and rows.columns[2] == "multiplier", "default columns")
    -- a single seed: sd 0; several trucks with labels; wheel-level columns
    local r1 = sweep.run { trucks = { truck.new(), truck.new():scale { KT = 3 } }, labels = { "base", "stiff" },
                           classes = "C", seeds = { 5 }, speeds = 50, wheels = true, progress = false }
    check(#r1 == 2 and r1[1].label == "base" and r1[2].label == "stiff" and r1[1].dlc_sd == 0, "trucks/labels/sd")
    near(r1[2].dlc3, mock_dlc("C", 5, 3, 50, 3), 1e-14, 0, "dlc3 of truck 2")
    near(r1[2].dlc3L, mock_dlc("C", 5, 3, 50, 3), 1e-14, 0, "wheel 3L")
  end)
end)

test("sweep.safe_speed: bisection to 1 km/h on the seed-averaged metric", function()
  with_mocks(function()
    -- kdmin5 = 1 - 1.9 * LEVEL * mean(1 + s/10) * v/1000 * 1.5 >= 0.5, seeds 1..4 (mean factor 1.25)
    for _, c in ipairs { "C", "D", "E" } do
      local lo = c == "E" and 5 or 10
      local vstar = 0.5 / 1.9 / (LEVEL[c] * 1.25 / 1000 * 1.5)
      calls.jobs = {}
      local v, info = sweep.safe_speed { class = c, progress = false, range = { lo, 120 } }
      check(v == math.floor(vstar), "class %s: safe speed %s, expected floor(%.4f)", c, tostring(v), vstar)
      check(info.limited_by:find("^kdmin .* < 0%.5 on axle 5"), "limited by %s", tostring(info.limited_by))
      check(#info.evaluated <= 2 + 7, "%d speeds evaluated", #info.evaluated)
      check(#calls.jobs == 4 * #info.evaluated, "%d jobs for %d speeds (4 seeds each)", #calls.jobs, #info.evaluated)
      for i = 2, #info.evaluated do check(info.evaluated[i].speed > info.evaluated[i - 1].speed, "evaluated sorted") end
    end
    -- a kdmax-only limit: 1 + 1.64 dlc5 <= 1.2, class C, 2 seeds (mean factor 1.15)
    local v = sweep.safe_speed { class = "C", seeds = 2, limits = { kdmax = 1.2 }, progress = false }
    check(v == math.floor(0.2 / 1.64 / (4 * 1.15 / 1000 * 1.5)), "kdmax limit: %s", tostring(v))
    -- tolerance 5 km/h
    local v5, i5 = sweep.safe_speed { class = "C", tol = 5, range = { 10, 110 }, progress = false }
    local vstar = 0.5 / 1.9 / (4 * 1.25 / 1000 * 1.5)
    check(v5 <= vstar and vstar - v5 < 5 and i5.tol == 5, "tol 5: %s for %.3f", tostring(v5), vstar)
    -- every limit holds in the whole range / none at its bottom
    local top, itop = sweep.safe_speed { class = "A", range = { 10, 40 }, progress = false }
    check(top == 40 and itop.note:find("top of the range"), "top: %s", tostring(top))
    local none, inone = sweep.safe_speed { class = "E", range = { 100, 120 }, progress = false }
    check(none == nil and inone.note:find("bottom of the range"), "bottom: %s", tostring(none))
    -- not monotonic: the safe speed is the highest below which every speed holds; a band
    -- that holds again higher up (N: 70-90 km/h) does not raise it
    local vb = sweep.safe_speed { class = "N", seeds = 1, progress = false }
    check(vb == 39, "bisection on class N: %s, expected 39", tostring(vb))
    calls.jobs = {}
    local vs, is = sweep.safe_speed { class = "N", seeds = 1, scan = 10, progress = false }
    check(vs == 39 and is.scan == 10 and is.fails_at == 40 and is.holds_again == 80,
      "scan on class N: %s (fails at %s, holds again at %s), expected 39, 40, 80", tostring(vs), tostring(is.fails_at),
      tostring(is.holds_again))
    check(#is.evaluated == 12 + 4 and #calls.jobs == #is.evaluated, "%d speeds evaluated", #is.evaluated)
    -- plain bisection cannot see a failing band between two speeds that hold; the scan does
    local vm = sweep.safe_speed { class = "M", seeds = 1, progress = false }
    check(vm == 120, "bisection on class M: %s, expected 120 (both ends hold)", tostring(vm))
    local vms, ims = sweep.safe_speed { class = "M", seeds = 1, scan = 10, progress = false }
    check(vms == 39 and ims.holds_again == 50, "scan on class M: %s, expected 39", tostring(vms))
    -- a list of speeds as the grid: the range is its ends
    local vl, il = sweep.safe_speed { class = "M", seeds = 1, scan = { 20, 35, 45, 72, 100 }, progress = false }
    check(vl == 39 and il.range[1] == 20 and il.range[2] == 100 and il.fails_at == 40, "list scan on class M: %s",
      tostring(vl))
    -- rows already run ('known') are used, not run again: only the bisection's speeds run
    local known = sweep.run { classes = { "M" }, seeds = 1, speeds = { 20, 35, 45, 72, 100 }, progress = false }
    calls.jobs = {}
    local vk, ik = sweep.safe_speed { class = "M", seeds = 1, scan = { 20, 35, 45, 72, 100 }, known = known,
      progress = false }
    check(vk == 39 and #ik.evaluated == #il.evaluated and #calls.jobs == #il.evaluated - 5,
      "known rows: %s, %d evaluated, %d jobs", tostring(vk), #ik.evaluated, #calls.jobs)
    check(known[1].ok == nil and known[1].why == nil, "the known rows are not marked")
    -- a custom acceptance test instead of limits: kdmin estimated as 1 - 1.9 dlc on every axle >= 0.6
    local vacc, iacc = sweep.safe_speed { class = "C", progress = false, accept = function(row)
      for a = 1, 5 do if 1 - 1.9 * row["dlc" .. a] < 0.6 then return false, "1 - 1.9 dlc < 0.6 on axle " .. a end end
      return true
    end }
    check(vacc == math.floor(0.4 / 1.9 / (4 * 1.25 / 1000 * 1.5)) and iacc.limited_by == "1 - 1.9 dlc < 0.6 on axle 5",
          "accept: %s (%s)", tostring(vacc), tostring(iacc.limited_by))
    local va = sweep.safe_speed { class = "A", scan = 10, range = { 10, 40 }, progress = false }
    check(va == 40, "scan, whole range safe: %s", tostring(va))
  end)
end)

test("sweep.safe_speeds: the searches of sweep.safe_speed stepped together, one batch per step", function()
  with_mocks(function()
    local function fit06(row)
      for a = 1, 5 do if 1 - 1.9 * row["dlc" .. a] < 0.6 then return false, "1 - 1.9 dlc < 0.6 on axle " .. a end end
      return true
    end
    -- searches of different roads first (no run shared), then ones that share roads and speeds
    local distinct = { { class = "C" }, { class = "D", scan = 10 }, { class = "N", seeds = 1, scan = 10 },
      { class = "M", seeds = 1 }, { class = "E", range = { 100, 120 } }, { class = "A", range = { 10, 40 } } }
    local shared = { { class = "C" }, { class = "C", accept = fit06 }, { class = "C", tol = 5, range = { 10, 110 } },
      { class = "C", limits = { kdmax = 1.2 } }, { class = "N", seeds = 1, scan = { 10, 30, 45, 80, 120 } } }
    for _, set in ipairs { distinct, shared } do
      local alone, steps, jobs = {}, 0, 0
      for i, so in ipairs(set) do
        calls.batches, calls.jobs = 0, {}
        local o = {}
        for k, v in pairs(so) do o[k] = v end
        o.progress = false
        local v, info = sweep.safe_speed(o)
        alone[i] = { speed = v, info = info }
        steps, jobs = math.max(steps, calls.batches), jobs + #calls.jobs
      end
      calls.batches, calls.jobs = 0, {}
      local many = { progress = false }
      for i, so in ipairs(set) do many[i] = so end
      local infos = sweep.safe_speeds(many)
      check(#infos == #set, "%d results for %d searches", #infos, #set)
      for i, a in ipairs(alone) do
        local b = infos[i]
        check(b.speed == a.speed and b.limited_by == a.info.limited_by and b.note == a.info.note
          and b.fails_at == a.info.fails_at and b.holds_again == a.info.holds_again,
          "search %d: %s (%s), alone %s (%s)", i, tostring(b.speed), tostring(b.note), tostring(a.speed), tostring(a.info.note))
        check(#b.evaluated == #a.info.evaluated, "search %d: %d rows, alone %d", i, #b.evaluated, #a.info.evaluated)
        for k, r in ipairs(a.info.evaluated) do
          local q = b.evaluated[k]
          check(q.speed == r.speed and q.ok == r.ok and q.why == r.why and q.dlc5 == r.dlc5 and q.kdmin2_sd == r.kdmin2_sd,
            "search %d, row %d (%g km/h) differs", i, k, r.speed)
        end
      end
      if set == distinct then
        check(calls.batches == steps and #calls.jobs == jobs, "%d batches and %d jobs; alone at most %d steps and %d jobs",
          calls.batches, #calls.jobs, steps, jobs)
      else
        -- a speed asked for by several searches of one road runs once
        check(calls.batches <= steps and #calls.jobs < jobs, "%d batches, %d jobs; alone %d steps, %d jobs",
          calls.batches, #calls.jobs, steps, jobs)
        local seen = {}
        for _, j in ipairs(calls.jobs) do
          check(not seen[j], "job %s ran twice", j)
          seen[j] = true
        end
      end
    end
    -- options outside the list are every search's defaults; a search's own win
    local d = sweep.safe_speeds { { class = "B" }, { class = "B", seeds = 4 }, seeds = 2, limits = { kdmax = 1.2 },
      progress = false }
    check(d[1].speed == sweep.safe_speed { class = "B", seeds = 2, limits = { kdmax = 1.2 }, progress = false }
      and d[2].speed == sweep.safe_speed { class = "B", seeds = 4, limits = { kdmax = 1.2 }, progress = false }
      and d[1].speed ~= d[2].speed, "defaults: %s, %s", tostring(d[1].speed), tostring(d[2].speed))
    fails("sweep.safe_speeds: give one or more searches", sweep.safe_speeds, { progress = false })
    fails("sweep.safe_speeds: search 2: option 'tol' must be > 0 km/h %(got 0%)", sweep.safe_speeds,
      { { class = "C" }, { tol = 0 } })
    fails("sweep.safe_speeds: search 1: option 'workers' is one of the call, not of a search", sweep.safe_speeds,
      { { workers = 2 } })
    fails("sweep.safe_speeds: unknown option 'sede' %(did you mean 'seeds'%?%)", sweep.safe_speeds, { { class = "C" }, sede = 1 })
    fails("sweep.safe_speeds: search 1 must be a table", sweep.safe_speeds, { "C" })
    fails("sweep.safe_speed: option 'range' must be the first and last speed of the list 'scan'", sweep.safe_speed,
      { scan = { 20, 40 }, range = { 10, 40 } })
    fails("sweep.safe_speed: option 'scan' as a list must hold two or more ascending speeds", sweep.safe_speed,
      { scan = { 40, 20 } })
    fails("sweep.safe_speed: option 'known'%[1%] must be a sweep row", sweep.safe_speed, { known = { 1 } })
  end)
end)

test("sweep errors name the option", function()
  with_mocks(function()
    fails("sweep.run: option 'speeds' %(km/h%) is required", sweep.run, { classes = { "C" } })
    fails("sweep.run: unknown option 'sped' %(did you mean 'speeds'%?%)", sweep.run, { sped = { 10 } })
    fails("sweep.run: option 'speeds'%[2%] must be a finite positive number %(got %-5%)", sweep.run, { speeds = { 10, -5 } })
    fails("sweep.run: give 'trucks' or 'multipliers', not both", sweep.run,
          { speeds = { 10 }, trucks = { truck.new() }, multipliers = { KT = { 1 } } })
    fails("sweep.run: multiplier XX = 2: .*unknown family 'XX'", sweep.run, { speeds = { 10 }, multipliers = { XX = { 2 } } })
    fails("sweep.run: option 'sim' must not set 'speed'", sweep.run, { speeds = { 10 }, sim = { speed = 3 } })
    fails("sweep.run: option 'seeds' must be >= 1", sweep.run, { speeds = { 10 }, seeds = 0 })
    fails("sweep.safe_speed: unknown limit 'kdmn' %(did you mean 'kdmin'%?%)", sweep.safe_speed, { limits = { kdmn = 0.5 } })
    fails("sweep.safe_speed: option 'range' must be {lo, hi}", sweep.safe_speed, { range = { 50, 20 } })
    fails("sweep.safe_speed: option 'tol' must be > 0", sweep.safe_speed, { tol = 0 })
    fails("sweep.safe_speed: option 'scan' must be a step in km/h", sweep.safe_speed, { scan = 0.5 })
    fails("sweep.safe_speed: option 'accept' must be a function", sweep.safe_speed, { accept = 1 })
    fails("sweep.safe_speed: option 'accept' failed at 10 km/h: .*boom", sweep.safe_speed,
          { accept = function() error("boom") end, progress = false })
  end)
end)

test("sweep.crossing: where a column crosses a level", function()
  local rows = {}
  for _, fam in ipairs { "KT", "K" } do
    for m = 2.5, 0.5, -0.5 do   -- unsorted on purpose
      rows[#rows + 1] = { family = fam, multiplier = m, nu = fam == "KT" and 1 + 0.3 * m or 1 + 0.2 * m * m }
    end
  end
  -- KT: 1 + 0.3 m = 1.56 at m = 1.8667 (linear, so interpolation is exact)
  near(sweep.crossing(rows, "multiplier", "nu", 1.56, { family = "KT" }), 0.56 / 0.3, 1e-12, 0, "KT crossing")
  -- K: between the grid points 1.5 (1.45) and 2 (1.8): linear interpolation of the samples
  near(sweep.crossing(rows, "multiplier", "nu", 1.56, { family = "K" }), 1.5 + 0.5 * (1.56 - 1.45) / (1.8 - 1.45), 1e-12, 0, "K")
  check(sweep.crossing(rows, "multiplier", "nu", 5, { family = "K" }) == nil, "never crossed")
  -- a sample on the level after one below is the crossing itself; the first sample is no crossing
  local x, dir = sweep.crossing(rows, "multiplier", "nu", 1 + 0.3 * 1.5, { family = "KT" })
  check(x == 1.5 and dir == "up", "crossing on a sample: %s %s", tostring(x), tostring(dir))
  check(sweep.crossing(rows, "multiplier", "nu", 1.15, { family = "KT" }) == nil, "the first sample is no crossing")
  -- a curve that falls through the level and rises again: the first crossing of each kind
  local hump = {}
  for i, v in ipairs { 2, 1, 0.5, 1, 3 } do hump[i] = { s = i, v = v } end
  local xd, dd = sweep.crossing(hump, "s", "v", 1.5)
  check(xd == 1.5 and dd == "down", "either: %s %s", tostring(xd), tostring(dd))
  check(sweep.crossing(hump, "s", "v", 1.5, nil, "down") == 1.5, "down")
  local xu, du = sweep.crossing(hump, "s", "v", 1.5, nil, "up")
  near(xu, 4.25, 1e-15, 0, "up: between (4, 1) and (5, 3)")
  check(du == "up", "direction up")
  check(sweep.crossing(hump, "s", "v", 5) == nil and sweep.crossing(hump, "s", "v", 0.1) == nil, "never crossed")
  hump[2].v = 0 / 0
  -- a NaN breaks the curve: the fall from 2 to 0.5 across it is not seen, the rise after it is
  check(sweep.crossing(hump, "s", "v", 1.5) == 4.25, "a NaN breaks the curve (%s)", tostring(sweep.crossing(hump, "s", "v", 1.5)))
  fails("sweep.crossing: argument 'direction' must be \"up\" or \"down\" %(got rising%)", sweep.crossing, hump, "s", "v", 1,
    nil, "rising")
  fails("sweep.crossing: row 1 has no numeric 'speed'", sweep.crossing, rows, "speed", "nu", 1)
end)

test("progress bar: drawn only on a terminal and when not quiet", function()
  local saved = rawget(_G, "vrsh")
  local function en(v, o) rawset(_G, "vrsh", v); local r = progress.enabled(o); rawset(_G, "vrsh", saved); return r end
  check(en({ quiet = false, tty = true }) == true, "terminal, not quiet")
  check(en({ quiet = true, tty = true }) == false, "quiet")
  check(en({ quiet = false, tty = false }) == false, "not a terminal")
  check(en({ quiet = false, tty = true }, { quiet = true }) == false, "quiet option")
  -- no vrsh table: not quiet, and stderr (a file under tests/run.sh) asked directly
  local redirected = os.execute("[ -t 2 ]") ~= true
  check(en(nil) == not redirected, "no vrsh table")
  local l = progress.line(50, 200, 30, "sweep", 20)
  check(l == "sweep [#####...............]  50/200  25%  elapsed 0:30  ETA 1:30", "line %q", l)
  check(progress.line(0, 10, 0, nil, 4):find("ETA %-%-:%-%-$"), "unknown ETA: %s", progress.line(0, 10, 0, nil, 4))
  check(progress.hms(3725) == "1:02:05", "hms")
  -- a forced bar writes \r-updates and clears its line at the end
  local out = { buf = {} }
  function out.write(self, ...) for _, s in ipairs { ... } do self.buf[#self.buf + 1] = s end end
  function out.flush() end
  local bar = progress.new(4, { force = true, out = out })
  -- repeated counts and redraws within 0.1 s are skipped, the final count never
  bar:update(1, 1); bar:update(1, 1); bar:update(2, 1.05); bar:update(3, 1.2); bar:update(4, 1.21); bar:finish()
  local s = table.concat(out.buf)
  check(select(2, s:gsub("\r", "")) == 4 and s:find(" 1/4 ") and not s:find(" 2/4 ") and s:find(" 3/4 ")
        and s:find("4/4 100%%") and s:sub(-4) == "\r\27[K", "bar output %q", s)
end)

-- Part 2: the real model ----------------------------------------------------------
local have_model = type(simulate) == "function" and type(truck) == "table" and type(truck.new) == "function"
  and type(road) == "table" and type(road.iso8608) == "function"
local have_batch = have_model and pcall(simulate_batch, {})

if have_model and have_batch then
  local ROAD = { length = 150, dx = 0.05 }

  test("sweep.run on the model equals seed means of direct simulate() runs", function()
    local rows = sweep.run { classes = { "C", "D" }, seeds = 2, speeds = { 40, 80 }, road = ROAD, workers = 2 }
    check(#rows == 4, "%d rows", #rows)
    local t = truck.new()
    for _, r in ipairs(rows) do
      local x = {}
      for s = 1, 2 do
        local rd = road.iso8608 { class = r.class, seed = s, length = ROAD.length, dx = ROAD.dx }
        x[s] = simulate(t, rd, { speed = r.speed, record = false }).axles
      end
      for a = 1, 5 do
        for _, m in ipairs { "dlc", "kdmin", "kdmax", "nu" } do
          local m1, m2 = x[1][a][m], x[2][a][m]
          near(r[m .. a], (m1 + m2) / 2, 1e-15, 0, string.format("%s %s %g %s%d", r.class, "mean", r.speed, m, a))
          near(r[m .. a .. "_sd"], math.abs(m1 - m2) / math.sqrt(2), 1e-12, 1e-15, m .. a .. "_sd")
        end
      end
    end
    check(rows[3].dlc > rows[1].dlc, "class D rougher than C at 40 km/h")
  end)

  test("sweep.run on the model: multipliers, prebuilt roads, wheel columns", function()
    local rd = road.iso8608 { class = "B", seed = 7, length = ROAD.length, dx = ROAD.dx }
    local rows = sweep.run { multipliers = { KT = { 1, 2 } }, roads = { { rd, label = "B7" } }, speeds = { 72 },
                             wheels = true, progress = false }
    check(#rows == 2 and rows[1].class == "B7" and rows[2].multiplier == 2, "rows")
    local direct = simulate(truck.new():scale { KT = 2 }, rd, { speed = 72, record = false })
    check(rows[2].dlc2 == direct.axles[2].dlc and rows[2].kdmin3L == direct.wheels[5].kdmin,
          "KT x2 row vs direct run: %.17g %.17g", rows[2].dlc2, direct.axles[2].dlc)
    check(rows[2].nu > rows[1].nu, "stiffer tyres, higher nu (%g vs %g)", rows[2].nu, rows[1].nu)
    -- percentile columns keep the axle apart from the percentile
    check(rows[2].kd_p05_2 == direct.axles[2].kd_p05 and rows[2].kd_p95_3L == direct.wheels[5].kd_p95
          and rows[2].kd_p05_2_sd == 0, "kd_p05_2 / kd_p95_3L")
    for k in pairs(rows[2]) do
      check(not k:match("^kd_p%d%d%d"), "ambiguous column %s", k)
    end
    check(sweep.column("kd_p95", 4) == "kd_p95_4" and sweep.column("dlc", "2L") == "dlc2L", "sweep.column")
  end)

  test("simulate_batch: 1 and 2 workers give identical results", function()
    local t = truck.new()
    local rd = road.iso8608 { class = "D", seed = 3, length = ROAD.length, dx = ROAD.dx }
    local jobs = {}
    for v = 20, 90, 10 do jobs[#jobs + 1] = { truck = t, road = rd, speed = v, record = false } end
    -- GSL's adaptive steppers too (one allocation per run, shared nothing)
    for _, m in ipairs { "rkf45", "rk8pd" } do jobs[#jobs + 1] = { truck = t, road = rd, speed = 60, method = m, record = false } end
    local r1 = simulate_batch(jobs, { workers = 1, progress = false })
    local r2 = simulate_batch(jobs, { workers = 2, progress = false })
    check(#r1 == #jobs and #r2 == #jobs, "result counts")
    for i = 1, #jobs do
      for a = 1, 5 do
        for _, m in ipairs { "dlc", "kdmin", "kdmax_peak", "kd_p05", "liftoff" } do
          local x1, x2 = r1[i].axles[a][m], r2[i].axles[a][m]
          check(x1 == x2 or (x1 ~= x1 and x2 ~= x2), "job %d axle %d %s: %.17g vs %.17g", i, a, m, x1, x2)
        end
      end
    end
    -- and the same as simulate() itself
    local d = simulate(t, rd, { speed = 50, record = false })
    check(d.axles[2].dlc == r1[4].axles[2].dlc, "batch vs simulate: %.17g vs %.17g", r1[4].axles[2].dlc, d.axles[2].dlc)
  end)

  test("simulate_batch: errors and a failing progress callback stop cleanly", function()
    local t = truck.new()
    local rd = road.iso8608 { class = "C", seed = 1, length = ROAD.length, dx = ROAD.dx }
    fails("simulate_batch: job 2: .*speed", simulate_batch, { { truck = t, road = rd, speed = 50 }, { truck = t, road = rd, speed = -5 } })
    fails("simulate_batch: job 1: 'truck' must be a truck", simulate_batch, { { truck = 1, road = rd, speed = 50 } })
    -- run-time failures (an RK4 step of 50 ms is refused by sim_run in the worker): the lowest failing job is named, although the
    -- longest job (4, at 20 km/h) is handed out first
    local bad = { { truck = t, road = rd, speed = 80 }, { truck = t, road = rd, speed = 50, dt = 0.05 },
                  { truck = t, road = rd, speed = 60 }, { truck = t, road = rd, speed = 20, dt = 0.05 } }
    for _, w in ipairs { 1, 2 } do
      fails("^simulate_batch: job 2: option 'dt' must be <=", simulate_batch, bad, { workers = w, progress = false })
    end
    fails("simulate_batch: option 'workers' must be an integer in 1%.%.1024 %(got 0%)", simulate_batch, {}, { workers = 0 })
    fails("simulate_batch: unknown option 'worker' %(did you mean workers%?%)", simulate_batch, {}, { worker = 2 })
    fails("simulate_batch: unknown option 'xyzzy' %(options: workers lanes progress quiet label%)", simulate_batch, {}, { xyzzy = 2 })
    fails("simulate_batch: option 'lanes' must be true or false %(got number%)", simulate_batch, {}, { lanes = 4 })
    -- an empty batch still checks its options; the job list's length is raw (no __len)
    fails("simulate_batch: option 'progress' must be a function%(done, total, elapsed%) or false %(got number%)",
          simulate_batch, {}, { progress = 1 })
    local lying = setmetatable({}, { __len = function() return -1 end })
    check(#simulate_batch(lying) == 0, "a __len of -1 is not a job count")
    local jobs = {}
    for i = 1, 40 do jobs[i] = { truck = t, road = rd, speed = 30 + i, record = false } end
    local seen = 0
    fails("stop here", simulate_batch, jobs, { workers = 2, progress = function(done)
      seen = seen + 1
      if done >= 2 then error("stop here") end
    end })
    check(seen >= 1, "callback never called")
    -- the session goes on: a new batch works
    check(#simulate_batch({ jobs[1] }, { progress = false }) == 1, "batch after a stopped batch")
  end)

  test("sweep.safe_speeds on the model: the results of sweep.safe_speed, to the bit, in fewer batches", function()
    local set = { { class = "D", seeds = 2 }, { class = "C", seeds = 2, limits = { dlc = 0.5 / 1.9, kdmax = 1.5 } },
      { class = "C", seeds = 2, scan = { 30, 60, 90 } }, { class = { class = "D", Gd0 = 512e-6, label = "D lower" },
        seeds = 1, scan = 30, range = { 30, 120 } } }
    local t = truck.new()
    local real_batch, batches, sizes = simulate_batch, 0, {}
    local function counting(jobs, opts) batches = batches + 1; sizes[#sizes + 1] = #jobs; return real_batch(jobs, opts) end
    local alone, steps = {}, 0
    for i, so in ipairs(set) do
      local o = { truck = t, road = ROAD, quiet = true }
      for k, v in pairs(so) do o[k] = v end
      batches = 0
      simulate_batch = counting
      local ok, v, info = pcall(sweep.safe_speed, o)
      simulate_batch = real_batch
      assert(ok, v)
      alone[i] = { speed = v, info = info }
      steps = math.max(steps, batches)
    end
    batches, sizes = 0, {}
    simulate_batch = counting
    local ok, infos = pcall(sweep.safe_speeds, { set[1], set[2], set[3], set[4], truck = t, road = ROAD, quiet = true })
    simulate_batch = real_batch
    assert(ok, infos)
    for i, a in ipairs(alone) do
      local b = infos[i]
      check(b.speed == a.speed and b.limited_by == a.info.limited_by, "search %d: %s (%s), alone %s (%s)", i,
        tostring(b.speed), tostring(b.limited_by), tostring(a.speed), tostring(a.info.limited_by))
      check(#b.evaluated == #a.info.evaluated, "search %d: %d rows, alone %d", i, #b.evaluated, #a.info.evaluated)
      for k, r in ipairs(a.info.evaluated) do
        for _, m in ipairs { "dlc", "kdmin", "kdmax", "nu" } do
          for ax = 1, 5 do
            local c = m .. ax
            check(b.evaluated[k][c] == r[c], "search %d, %g km/h: %s %.17g, alone %.17g", i, r.speed, c,
              b.evaluated[k][c], r[c])
          end
        end
      end
    end
    check(batches <= steps and batches >= 2, "%d batches; the longest search alone took %d", batches, steps)
    check(sizes[1] >= 2 * 2 + 2 * 2 + 3 * 2 + 4, "the first batch holds every search's first speeds (%d jobs)", sizes[1])
  end)

  test("safe speed on the model: limits hold at v and fail at v + 1", function()
    local v, info = sweep.safe_speed { class = "D", seeds = 2, road = ROAD, range = { 10, 120 } }
    check(v ~= nil, "no safe speed found: %s", tostring(info.note))
    local rds = { road.iso8608 { class = "D", seed = 1, length = ROAD.length, dx = ROAD.dx },
                  road.iso8608 { class = "D", seed = 2, length = ROAD.length, dx = ROAD.dx } }
    local function ok_at(speed)
      local t = truck.new()
      local a1 = simulate(t, rds[1], { speed = speed, record = false }).axles
      local a2 = simulate(t, rds[2], { speed = speed, record = false }).axles
      for a = 1, 5 do
        if (a1[a].kdmin + a2[a].kdmin) / 2 < 0.5 or (a1[a].kdmax + a2[a].kdmax) / 2 > 1.5 then return false end
      end
      return true
    end
    check(ok_at(v), "limits broken at the returned %g km/h", v)
    if v < 120 then check(not ok_at(v + 1), "limits also hold at %g km/h (bisection not to 1 km/h)", v + 1) end
  end)

  test("Ctrl-C (SIGINT) stops a long batch promptly and the program exits cleanly", function()
    local vrsh = os.getenv("VRSH") or "./vrsh"
    local script = tmpname(".lua")
    local f = assert(io.open(script, "w"))
    f:write([[
      local t, r = truck.new(), road.iso8608{class = "C", length = 3000, dx = 0.05}
      local jobs = {}
      for i = 1, 32 do jobs[i] = {truck = t, road = r, speed = 10 + i / 10, record = false} end
      io.stdout:write("started\n"); io.stdout:flush()
      simulate_batch(jobs, {workers = 2})
      print("finished")
    ]])
    f:close()
    local errf = tmpname(".err")
    local t0 = os.time()
    -- SIGINT after 1 s; the uninterrupted batch takes far longer (32 x 300 s simulated)
    local p = io.popen(vrsh .. " " .. script .. " 2>" .. errf .. " & pid=$!; sleep 1; kill -INT $pid; wait $pid; echo status=$?")
    local out = p:read("a"); p:close()
    local wall = os.difftime(os.time(), t0)
    local err = io.open(errf):read("a")
    check(out:find("started") and not out:find("finished"), "output %q", out)
    check(out:find("status=1\n") and err:find("interrupted"), "status/stderr: %q / %q", out, err)
    check(wall <= 6, "took %d s to stop", wall)
  end)
end

test("sweep errors name the sweep, not lua/sweep.lua, and check the range up front", function()
  local e = fails("^sweep%.run: simulate_batch: job 1: option 'dt' must be <=", sweep.run,
    { classes = { "C" }, speeds = { 50 }, seeds = 1, road = { length = 100 }, sim = { dt = 0.05 } })
  check(not e:find("sweep%.lua"), "internal position in %q", e)
  fails("sweep.safe_speed: option 'range' must be {lo, hi} in km/h with 0 < lo < hi <= 300",
    sweep.safe_speed, { class = "C", range = { 10, 1000 }, road = { length = 100 } })
end)
