-- bench.lua — vrsh's benchmark (`make bench`; issue 5).  Prints one table of
-- figures, each the median of several repetitions (BENCH_REPS, default 5),
-- with the machine it ran on; BENCH_OUT=file also writes the table there as
-- markdown (bench/RESULTS.md is one such run); BENCH_ONLY=14 runs sections 1
-- and 4 only.  The last rows ("T targets") set issue 18's targets against
-- what this run measured, scaled by the machine's speed (needs section 1).  Run from the source tree:
-- it needs build/bench/clock.so (wall clock) and build/bench/bench_core (the
-- right-hand side timed alone), both built by `make bench`.
--
-- Times: "wall" is elapsed time, "cpu" this process's CPU time; on a busy
-- machine wall time also counts the time spent waiting for a core, so the
-- single-thread figures give both.
local clock = assert(package.loadlib("build/bench/clock.so", "luaopen_clock"))()
local REPS = tonumber(os.getenv("BENCH_REPS")) or 5
local VRSH = os.getenv("VRSH") or "./vrsh"
local fmt = string.format

local rows = {}         -- { section, figure, value } for the final table
local function row(sec, what, value) rows[#rows + 1] = { sec, what, value } end
local function say(...) io.stderr:write(fmt(...), "\n") end   -- progress

local function median(v)
  local s = {}
  for i = 1, #v do s[i] = v[i] end
  table.sort(s)
  local n = #s
  return n % 2 == 1 and s[(n + 1) // 2] or 0.5 * (s[n // 2] + s[n // 2 + 1])
end

-- median wall and cpu seconds of f() over reps runs, and f's last result
local function timeit(reps, f)
  local w, c, res = {}, {}, nil
  for i = 1, reps do
    collectgarbage()
    local w0, c0 = clock.wall(), clock.cpu()
    res = f()
    w[i], c[i] = clock.wall() - w0, clock.cpu() - c0
  end
  return median(w), median(c), res
end

local function sh(cmd)
  local p = assert(io.popen(cmd))
  local out = p:read("a")
  p:close()
  return out
end

local function cpu_model()
  local f = io.open("/proc/cpuinfo")
  if not f then return "unknown" end
  local s = f:read("a")
  f:close()
  return s:match("model name%s*:%s*([^\n]+)") or "unknown"
end

local function cores()
  return tonumber(sh("getconf _NPROCESSORS_ONLN 2>/dev/null"):match("%d+")) or 1
end

local NCORES = cores()
-- what the sections measured for issue 18's targets (section "T" below)
local got = {}
-- the old hand-written code's RK4 loop alone, x real time (bench_core),
-- taken just before and after a figure that is scaled by it: the VM's
-- speed changes by half within seconds, so a figure is set against the
-- old code's rate of the same moment (nil without bench_core)
local function old_rate()
  local out = sh("BENCH_CORE_ONLY=old build/bench/bench_core 2>/dev/null")
  return tonumber(out:match("paper_rk4_x_realtime%s+(%S+)"))
end
local function beside(f)
  local o1 = old_rate()
  local a, b, c = f()
  local o2 = old_rate()
  return a, b, c, o1 and o2 and 0.5 * (o1 + o2)
end
local HZ = tonumber(sh("getconf CLK_TCK 2>/dev/null"):match("%d+")) or 100

-- CPU seconds the whole machine has been busy (all processes, /proc/stat)
local function busy()
  local f = io.open("/proc/stat")
  if not f then return 0 end
  local line = f:read("l")
  f:close()
  local v, sum = {}, 0
  for x in line:gmatch("%d+") do v[#v + 1] = tonumber(x) end
  -- user nice system idle iowait irq softirq steal: all but idle and iowait
  for i, x in ipairs(v) do if i <= 8 and i ~= 4 and i ~= 5 then sum = sum + x end end
  return sum / HZ
end
local function g(x, d) return fmt("%." .. (d or 3) .. "g", x) end

---------------------------------------------------------------------------
-- 1. one run: class C, 72 km/h, 1000 m, default method (rk4, dt 1 ms)
---------------------------------------------------------------------------
local T = truck.new()
local R1000 = road.iso8608 { class = "C", length = 1000, seed = 1 }
local function one(opts)
  local o = { speed = 72 }
  for k, v in pairs(opts or {}) do o[k] = v end
  return function() return simulate(T, R1000, o) end
end

-- BENCH_ONLY=45 runs sections 4 and 5 only
local ONLY = os.getenv("BENCH_ONLY")
local function want(n) return not ONLY or ONLY == "" or ONLY:find(tostring(n), 1, true) ~= nil end

if want(1) then
  say("1. one run ...")
  local rhs_core = {}
  for line in sh("build/bench/bench_core"):gmatch("[^\n]+") do
    local k, v = line:match("^(%S+)%s+(%S+)$")
    if k then rhs_core[k] = tonumber(v) end
  end

  for _, rec in ipairs { true, false } do
    local w, c, res = timeit(REPS, one { record = rec })
    local tag = rec and "record on" or "record off"
    if not rec then
      got.one = res.duration / w
      -- each run beside the old code's rate of its moment
      local ratios = {}
      for i = 1, REPS do
        local wi, _, ri, o = beside(function() return timeit(1, one { record = false }) end)
        if o then ratios[i] = ri.duration / wi / o end
      end
      if #ratios > 0 then got.one_ratio = median(ratios) end
    end
    row("1 one run", fmt("simulated s per wall s, %s", tag), fmt("%.0f (cpu: %.0f)", res.duration / w, res.duration / c))
    if rec then
      row("1 one run", "RHS evaluations per simulated s", fmt("%.0f", res.rhs_calls / res.duration))
    end
    row("1 one run", fmt("ns per evaluation in the loop, %s", tag),
      fmt("%.0f (cpu: %.0f)", w / res.rhs_calls * 1e9, c / res.rhs_calls * 1e9))
  end
  got.old = rhs_core.paper_rk4_x_realtime
  row("1 one run", "ns per RHS alone (cpu; no loop, no statistics)", g(rhs_core.rhs_ns))
  -- the general vehicle engine beside the hand-written 14-DOF code it
  -- replaced (bench/paper_rhs.c), on the same states and in the same loop
  row("1 one run", "general engine / old hand-written RHS, ns (speed ratio)", fmt("%s / %s (%.3f)",
    g(rhs_core.rhs_ns), g(rhs_core.paper_rhs_ns), rhs_core.paper_rhs_ns / rhs_core.rhs_ns))
  row("1 one run", "same RK4 loop, x real time: general / old (speed ratio)", fmt("%.0f / %.0f (%.3f)",
    rhs_core.rk4_x_realtime, rhs_core.paper_rk4_x_realtime, rhs_core.rk4_x_realtime / rhs_core.paper_rk4_x_realtime))
  row("1 one run", "build a vehicle (statics) / its RK4 stability check (cpu, us)",
    fmt("%s / %s", g(rhs_core.build_us), g(rhs_core.stability_us)))
  row("1 one run", "  of which 10 road evaluations / 6 tanh (ns)",
    fmt("%s / %s", g(rhs_core.road10_ns), g(rhs_core.tanh6_ns)))
  row("1 one run", "ns per road evaluation, 1 km / 100 km road", fmt("%s / %s",
    g(rhs_core.road10_ns / 10), g(rhs_core.road10_long_ns / 10)))
  row("1 one run", "fixed cost of a whole 0.1 s run, the limit cached (cpu, us)", g(rhs_core["run_0.1s_us"]))
  -- every library vehicle, the same road and speed
  for _, v in ipairs(truck.library()) do
    local tv = truck.new(v.name)
    for _, rec in ipairs { true, false } do
      local w, c, res = timeit(REPS, function() return simulate(tv, R1000, { speed = 72, record = rec }) end)
      local ndof = #res:columns() - 1 - #res.wheels - #res.suspension
      row("1 one run", fmt("%s (%d axles, %d DOFs), x real time, %s", v.name, v.axles, ndof,
        rec and "record on" or "record off"),
        fmt("%.0f (cpu: %.0f)", res.duration / w, res.duration / c))
    end
  end
end

---------------------------------------------------------------------------
-- 2. each method, speed beside DLC error against a tightly converged run
---------------------------------------------------------------------------
if want(2) then
  say("2. methods ...")
  local _, _, tight = timeit(1, one { method = "rk8pd", rtol = 1e-10, atol = 1e-12, record = false })
  -- worst relative DLC error over the 10 wheels and 5 axles
  local function dlc_err(res)
    local worst = 0
    for w = 1, 10 do
      worst = math.max(worst, math.abs(res.wheels[w].dlc - tight.wheels[w].dlc) / tight.wheels[w].dlc)
    end
    for a = 1, 5 do
      worst = math.max(worst, math.abs(res.axles[a].dlc - tight.axles[a].dlc) / tight.axles[a].dlc)
    end
    return worst
  end
  local METHODS = {
    { "rk4 dt 1 ms (default)", {} },
    { "rk4 dt 0.5 ms", { dt = 5e-4 } },
    { "rkf45 rtol 1e-6", { method = "rkf45" } },
    { "rkck rtol 1e-6", { method = "rkck" } },
    { "rk8pd rtol 1e-6", { method = "rk8pd" } },
  }
  for _, m in ipairs(METHODS) do
    local w, c, res = timeit(REPS, one(m[2]))
    row("2 methods", m[1], fmt("%.0f sim s/wall s (cpu %.0f), %.0f RHS/sim s, %.0f ns/RHS, DLC error %.2g",
      res.duration / w, res.duration / c, res.rhs_calls / res.duration, w / res.rhs_calls * 1e9, dlc_err(res)))
  end
  row("2 methods", "reference", "rk8pd rtol 1e-10 atol 1e-12; error = max over wheels and axles of |dlc/dlc_ref - 1|")
end

---------------------------------------------------------------------------
-- 3. roads: generation and CSV load
---------------------------------------------------------------------------
if want(3) then
  say("3. roads ...")
  local w, c = timeit(REPS, function() return road.iso8608 { class = "C", length = 10000, dx = 0.05 } end)
  row("3 roads", "iso8608 class C, 10 km two tracks at 0.05 m (2e5 samples), ms", fmt("%.1f (cpu %.1f)", w * 1e3, c * 1e3))
  local w2, c2 = timeit(REPS, function() return road.iso8608 { class = "C", length = 100000, dx = 0.05 } end)
  row("3 roads", "iso8608 class C, 100 km (2e6 samples), ms", fmt("%.1f (cpu %.1f): %.1fx the 10 km time",
    w2 * 1e3, c2 * 1e3, c2 / c))
  local path = os.tmpname() .. ".csv"
  road.iso8608 { class = "C", length = (1e6 - 1) * 0.05, dx = 0.05 }:save(path)
  local wl, cl = timeit(REPS, function() return road.load(path) end)
  row("3 roads", "road.load of a 10^6-sample CSV (x,left,right), ms", fmt("%.0f (cpu %.0f)", wl * 1e3, cl * 1e3))
  os.remove(path)
end

---------------------------------------------------------------------------
-- 4. a batch of 200 runs on 1 worker and on every core
---------------------------------------------------------------------------
if want(4) then
  say("4. batch ...")
  -- the lanes' RK4 loop alone (bench_core's BENCH_CORE_ONLY=lanes): four
  -- runs, their k1, the step and the two roads, with and without the roads
  do
    local out = sh("BENCH_CORE_ONLY=lanes build/bench/bench_core 2>/dev/null")
    local a, b = tonumber(out:match("lanes_step_ns%s+(%S+)")), tonumber(out:match("lanes_step_noroad_ns%s+(%S+)"))
    if a and b then
      row("4 batch", "the lanes' RK4 loop alone, ns per step of 4 runs: all / without the roads",
        fmt("%.0f / %.0f (%.0f ns per right-hand side per lane, its roads and RK4 sums included)", a, b, a / 16))
    end
  end
  -- 200 runs of one vehicle: 5 classes x 10 speeds x 4 seeds, 500 m
  local function jobs_for(t)
    local jobs = {}
    for _, cls in ipairs { "A", "B", "C", "D", "E" } do
      for seed = 1, 4 do
        local r = road.iso8608 { class = cls, length = 500, seed = seed }
        for v = 30, 120, 10 do
          jobs[#jobs + 1] = { truck = t, road = r, speed = v, record = false }
        end
      end
    end
    return jobs
  end
  local FIELDS = { "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" }
  local function ndiff(ra, rb)
    local diff = 0
    for i = 1, #ra do
      local a, b = ra[i], rb[i]
      for w = 1, #a.wheels do for _, f in ipairs(FIELDS) do if a.wheels[w][f] ~= b.wheels[w][f] then diff = diff + 1 end end end
      for x = 1, #a.axles do for _, f in ipairs(FIELDS) do if a.axles[x][f] ~= b.axles[x][f] then diff = diff + 1 end end end
      for k = 1, #a.suspension do
        if a.suspension[k].bumpstop ~= b.suspension[k].bumpstop
          or a.suspension[k].max_compression ~= b.suspension[k].max_compression then diff = diff + 1 end
      end
    end
    return diff
  end
  -- one run per configuration in turn, repeated, so that a change in the
  -- machine's load hits all alike; the best of the repetitions is shown
  -- too (the run least disturbed by other processes)
  local function batch(name, t)
    local jobs = jobs_for(t)
    local CONF = {
      { "one run at a time (lanes = false), 1 worker", { workers = 1, lanes = false } },
      { "lanes, 1 worker", { workers = 1 } },
      { fmt("lanes, %d workers", NCORES), { workers = NCORES } },
    }
    local reps = math.max(1, REPS // 2 + 1)
    local ws, cs, res, rs = {}, {}, {}, {}
    local others_t, others_cpu = 0, 0     -- other processes' CPU during the parallel runs
    for k = 1, #CONF do ws[k], cs[k] = {}, {} end
    for i = 1, reps do
      for k, c in ipairs(CONF) do
        local o = { quiet = true }
        for key, v in pairs(c[2]) do o[key] = v end
        local b0 = busy()
        local w, cpu, r, old = beside(function() return timeit(1, function() return simulate_batch(jobs, o) end) end)
        if k == 2 and old then
          rs[i] = 0
          for j = 1, #jobs do rs[i] = rs[i] + r[j].duration end
          rs[i] = rs[i] / w / old
        end
        if k == #CONF then others_cpu, others_t = others_cpu + math.max(0, busy() - b0 - cpu), others_t + w end
        ws[k][i], cs[k][i], res[k] = w, cpu, r
      end
    end
    local sim = 0
    for i = 1, #jobs do sim = sim + res[1][i].duration end
    local w = {}
    for k, c in ipairs(CONF) do
      w[k] = median(ws[k])
      local best = math.min(table.unpack(ws[k]))
      row("4 batch", fmt("%s, %d runs, %s, s", name, #jobs, c[1]), fmt("%.2f (%.0fx real time; best of %d: %.2f s, %.0fx)", w[k], sim / w[k], reps, best, sim / best))
    end
    row("4 batch", fmt("%s: lanes against one run at a time, 1 worker (speed-up)", name), fmt("%.2f", w[1] / w[2]))
    row("4 batch", fmt("%s: %d workers against 1, lanes (speed-up)", name, NCORES),
      fmt("%.2f (other processes meanwhile: %.2f of %d cores)", w[2] / w[3], others_cpu / others_t, NCORES))
    local d = ndiff(res[1], res[2]) + ndiff(res[1], res[3])
    row("4 batch", fmt("%s: results with lanes and workers identical to one at a time", name),
      d == 0 and "yes (every factor bit for bit)" or fmt("NO: %d values differ", d))
    return sim / w[2], sim / w[3], #rs > 0 and median(rs) or nil
  end
  row("4 batch", "the runs", "5 classes x 10 speeds 30..120 km/h x 4 seeds, 500 m, record off")
  local paper, paper2, ratio = batch("paper truck", T)
  local T6 = truck.new("tractor6")
  local six = batch("tractor6", T6)
  got.batch, got.batch2, got.six, got.batch_ratio = paper, paper2, six / paper, ratio
  row("4 batch", "tractor6 / paper truck, x real time per core with lanes", fmt("%.2f", six / paper))
  -- the same with the two vehicles' batches alternating (3 pairs, lanes, 1
  -- worker, sums of CPU time): the two figures above are minutes apart,
  -- and the VM's speed changes within seconds
  local jp, js = jobs_for(T), jobs_for(T6)
  local cpu, sim = { 0, 0 }, { 0, 0 }
  for i = 1, 3 do
    for _, k in ipairs(i % 2 == 1 and { 1, 2 } or { 2, 1 }) do
      local _, c, r = timeit(1, function() return simulate_batch(k == 1 and jp or js, { workers = 1, quiet = true }) end)
      cpu[k] = cpu[k] + c
      for j = 1, #r do sim[k] = sim[k] + r[j].duration end
    end
  end
  got.six_alt = (sim[2] / cpu[2]) / (sim[1] / cpu[1])
  row("4 batch", "tractor6 / paper truck, per core with lanes, the batches alternating (3 pairs)", fmt("%.2f", got.six_alt))
  -- what this machine gives two processes that share nothing: two copies of
  -- the old code's loop at once, each against one alone (3 rounds, sums);
  -- the workers' speed-up can reach twice that at most
  if NCORES >= 2 then
    local one, two = 0, 0
    local cmd = "BENCH_CORE_ONLY=old1 build/bench/bench_core 2>/dev/null"
    for _ = 1, 3 do
      one = one + (tonumber(sh(cmd):match("paper_rk4_x_realtime%s+(%S+)")) or 0)
      for x in sh("(" .. cmd .. " & " .. cmd .. "; wait)"):gmatch("paper_rk4_x_realtime%s+(%S+)") do
        two = two + tonumber(x) / 2
      end
    end
    if one > 0 and two > 0 then
      got.pair = two / one
      row("4 batch", "the machine: two processes at once, each against one alone (the old code's loop)",
        fmt("%.2f (2 cores give at most %.2fx one)", got.pair, 2 * got.pair))
    end
  end
end

---------------------------------------------------------------------------
-- 5. memory: peak RSS of child processes
---------------------------------------------------------------------------
if want(5) then
  say("5. memory ...")
  -- the child builds a 36 km class C road, runs at 36 km/h for `dur` s and
  -- prints its VmHWM (kB) and sample count
  local function peak(dur, rec)
    local code = fmt([[local r = road.iso8608{class = 'C', length = 36100, seed = 3}
local res = %s
local f = io.open('/proc/self/status'); local s = f:read('a'); f:close()
print(s:match('VmHWM:%%s*(%%d+)'), res and res.recorded or 0)]],
      dur > 0 and fmt("simulate(truck.new(), r, {speed = 36, duration = %g, record = %s})", dur, tostring(rec))
      or "nil")
    local path = os.tmpname()
    local f = assert(io.open(path, "w"))
    f:write(code)
    f:close()
    local out = sh(fmt("%s -q %s", VRSH, path))
    os.remove(path)
    local kb, n = out:match("(%d+)%s+(%d+)")
    assert(kb, "memory child failed: " .. out)
    return tonumber(kb) * 1024, tonumber(n)
  end
  local base = peak(0, false)
  local off10, off60 = peak(600, false), peak(3600, false)
  row("5 memory", "peak RSS: vrsh with the 36 km road, no run, MB", fmt("%.1f", base / 2 ^ 20))
  row("5 memory", "peak RSS, record off: 10 min / 60 min simulated, MB", fmt("%.1f / %.1f (60 min - 10 min: %+.2f MB)",
    off10 / 2 ^ 20, off60 / 2 ^ 20, (off60 - off10) / 2 ^ 20))
  local on5, n5 = peak(300, true)
  local on10, n10 = peak(600, true)
  row("5 memory", "peak RSS, record on: 5 min / 10 min simulated, MB", fmt("%.1f / %.1f", on5 / 2 ^ 20, on10 / 2 ^ 20))
  row("5 memory", "bytes per recorded sample (31 doubles = 248 B)", fmt("%.0f", (on10 - on5) / (n10 - n5)))
end

---------------------------------------------------------------------------
-- 6. the paper reproduction
---------------------------------------------------------------------------
if want(6) then
  say("6. paper ...")
  local f = io.open("scenarios/paper.lua")
  if f then
    f:close()
    -- into a scratch directory (its tables and plots are not kept)
    local dir = os.tmpname()
    os.remove(dir)
    local w0 = clock.wall()
    local ok = os.execute(fmt("%s -q scenarios/paper.lua %s > /dev/null", VRSH, dir))
    local w = clock.wall() - w0
    os.execute(fmt("rm -rf '%s'", dir))
    if ok then got.paper = w end
    row("6 paper", fmt("scenarios/paper.lua wall time (one run, %d cores), s", NCORES),
      ok and fmt("%.1f", w) or fmt("failed after %.1f s", w))
  else
    row("6 paper", "scenarios/paper.lua wall time", "not available")
  end
end

---------------------------------------------------------------------------
-- 7. linear analysis: spectral DLC beside the time domain
---------------------------------------------------------------------------
if want(7) then
  say("7. spectral ...")
  local tp = truck.new()
  local w1, c1 = timeit(REPS * 4, function() return spectral.dlc(tp, "C", { speed = 72, points = 1000 }) end)
  row("7 spectral", "spectral DLC, paper truck, one speed, 1000 frequencies (ms)", fmt("%.2f (cpu: %.2f)", w1 * 1e3, c1 * 1e3))
  local w2, c2 = timeit(REPS, function() return spectral.dlc(tp, "C", { speed = 72 }) end)
  row("7 spectral", "  the same at the default 2000 frequencies (ms)", fmt("%.2f (cpu: %.2f)", w2 * 1e3, c2 * 1e3))
  local speeds = {}
  for v = 10, 130, 10 do speeds[#speeds + 1] = v end
  local classes = { "A", "B", "C", "D", "E" }
  local wm, cm = timeit(REPS, function()
    for _, cl in ipairs(classes) do spectral.dlc(tp, cl, { speeds = speeds }) end
    return true
  end)
  row("7 spectral", "13-speed x 5-class map, spectral (s)", fmt("%.3f (cpu: %.3f)", wm, cm))
  -- the same map in the time domain: one 500 m road per point, every core
  local jobs = {}
  for _, cl in ipairs(classes) do
    local r = road.iso8608 { class = cl, length = 500, seed = 1 }
    for _, v in ipairs(speeds) do jobs[#jobs + 1] = { truck = tp, road = r, speed = v, record = false } end
  end
  local wt, ct = timeit(1, function() return simulate_batch(jobs) end)
  row("7 spectral", fmt("the same map in the time domain, 500 m per point, %d cores (s)", NCORES),
    fmt("%.2f (cpu: %.2f; %.0fx the spectral map)", wt, ct, wt / wm))
  local t6 = truck.new("tractor6")
  local w6 = timeit(REPS, function() return spectral.dlc(t6, "C", { speed = 72, points = 1000 }) end)
  row("7 spectral", "spectral DLC, tractor6 (18 DOFs), one speed, 1000 frequencies (ms)", fmt("%.2f", w6 * 1e3))
end

---------------------------------------------------------------------------
-- 8. a fleet: 1000 passes of the paper's truck over 1 km of level C
---------------------------------------------------------------------------
if want(8) then
  say("8. fleet ...")
  local r = road.iso8608 { class = "C", length = 1000, seed = 1 }
  local w, c, f = timeit(1, function()
    return fleet.run { road = r, vehicles = { truck.new() }, passes = 1000, speed = { mean = 72, sd = 5 }, progress = false }
  end)
  local simulated = 0
  for _, p in ipairs(f.passes) do simulated = simulated + 1000 / (p.speed / 3.6) end
  row("8 fleet", fmt("1000 passes of the paper's truck over 1 km, %d cores (s)", NCORES),
    fmt("%.1f (cpu: %.1f; %.0fx real time in all)", w, c, simulated / w))
end

---------------------------------------------------------------------------
-- 9. the cluster build: a 400-run sweep on 1, 2 and 4 ranks
---------------------------------------------------------------------------
if want(9) then
  local f = io.open("vrsh-mpi")
  local mpirun = os.execute("command -v mpirun >/dev/null 2>&1")
  if not f or not mpirun then
    row("9 cluster", "400-run sweep under mpirun", "not built (make MPI=1) or no mpirun")
  else
    f:close()
    say("9. cluster ...")
    local function run(cmd)
      local p = io.popen(cmd .. " 2>/dev/null")
      local s = p:read("a"); p:close()
      local n, w, v = s:match("(%d+) ([%d.]+) (%S+)")
      return tonumber(n), tonumber(w), v
    end
    local n0, w0, v0 = run(VRSH .. " -q bench/mpi_sweep.lua")
    row("9 cluster", "400-run sweep, plain build, one process (s)", w0 and fmt("%.2f", w0) or "failed")
    for _, ranks in ipairs { 1, 2, 4 } do
      local n, w, v = run(fmt("mpirun --allow-run-as-root --oversubscribe --bind-to none -n %d ./vrsh-mpi -q bench/mpi_sweep.lua", ranks))
      row("9 cluster", fmt("the same on %d rank%s (%s), s", ranks, ranks > 1 and "s" or "",
        ranks * 2 > NCORES and fmt("oversubscribed: %d ranks x %d threads on %d cores", ranks, NCORES, NCORES) or "every core"),
        w and fmt("%.2f (%s; same result: %s)", w, w0 and fmt("%.2fx one process", w0 / w) or "-", tostring(v == v0)) or "failed")
      if ranks == 1 and w and w0 then
        row("9 cluster", "  MPI path overhead per job (1 rank against the plain build), ms", fmt("%.3f", (w - w0) / n * 1e3))
      end
    end
  end
end

---------------------------------------------------------------------------
-- T. issue 18's targets, scaled to this machine: they were set on the VM of
-- 2026-12-15, where the old hand-written RHS of the paper's truck
-- (bench/paper_rhs.c) ran at 1759x real time in bench_core's RK4 loop; the
-- same loop measured in this run (section 1) gives the machine's factor,
-- so "2500x there" is 2500 x factor here.  VMs of one kind differ by 2x
-- and more from day to day, so only such ratios compare across runs.
---------------------------------------------------------------------------
if got.old then
  local f = got.old / 1759
  row("T targets", "machine factor: the old code's RK4 loop here / on 2026-12-15 (1759x)", fmt("%.0f / 1759 = %.2f", got.old, f))
  -- scaled: a rate against the old code's (else a plain ratio)
  local function target(what, have, want, scaled)
    if not have then return end
    row("T targets", what, fmt("%.0fx against %.0fx%s: %s", have, want, scaled and " scaled" or "",
      have >= want and "met" or fmt("not met (%.2f of it)", have / want)))
  end
  target("one run, record off, >= 2500x there", got.one, 2500 * f, true)
  target("batch of 200, 1 worker, >= 5000x there", got.batch, 5000 * f, true)
  -- the same against the old code's rate beside each run (median of the runs)
  local function against(what, have, want)
    if not have then return end
    local f = math.abs(have - want) < 0.005 and "%.3fx the old code against %.3fx: %s" or "%.2fx the old code against %.2fx: %s"
    row("T targets", what, fmt(f, have, want, have >= want and "met" or "not met"))
  end
  against("one run, record off, each run beside the old code (2500 / 1759)", got.one_ratio, 2500 / 1759)
  against("batch of 200, 1 worker, each run beside the old code (5000 / 1759)", got.batch_ratio, 5000 / 1759)
  -- the finest of the three: the run and the old code's loop alternating
  -- in one process (bench_core's BENCH_CORE_ONLY=targets: 20 pairs of a
  -- one run and 10 s of the old loop; 3 batches with 2 s of the old loop
  -- after each job), sums of CPU time; repeated, the ratios stay within 2 %
  local out = sh("BENCH_CORE_ONLY=targets build/bench/bench_core 2>/dev/null")
  local one_alt, batch_alt = tonumber(out:match("one_ratio%s+(%S+)")), tonumber(out:match("batch_ratio%s+(%S+)"))
  against("one run, record off, alternating with the old code in one process (2500 / 1759)", one_alt, 2500 / 1759)
  against("batch of 200, 1 worker, alternating with the old code in one process (5000 / 1759)", batch_alt, 5000 / 1759)
  local function ratio(what, have, want)
    if not have then return end
    -- three decimals where two would round onto the bound ("1.90: not met")
    local f = math.abs(have - want) < 0.005 and "%.3f: %s" or "%.2f: %s"
    row("T targets", what, fmt(f, have, have >= want and "met" or "not met"))
  end
  if got.batch and got.batch2 then
    ratio(fmt("batch on %d workers >= 1.9x of 1 worker", NCORES), got.batch2 / got.batch, 1.9)
    if got.pair then
      row("T targets", "  the same against what two processes that share nothing get here",
        fmt("%.2f of %.2f", got.batch2 / got.batch, 2 * got.pair))
    end
  end
  ratio("tractor6 per core >= 0.8x the paper truck's", got.six, 0.8)
  ratio("tractor6 per core >= 0.8x the paper truck's, the batches alternating", got.six_alt, 0.8)
  if got.paper then
    -- a time: the target is met when the scaled time is not exceeded
    local want = 8 / f
    row("T targets", "scenarios/paper.lua < 8 s there", fmt("%.1f s against %.1f s scaled: %s", got.paper, want,
      got.paper < want and "met" or fmt("not met (%.2fx the time)", got.paper / want)))
  end
end

---------------------------------------------------------------------------
-- the table
---------------------------------------------------------------------------
local head = {
  fmt("vrsh benchmark, %s", os.date("!%Y-%m-%d %H:%M UTC")),
  fmt("CPU: %s, %d cores online; load average at the end: %s", cpu_model(), NCORES,
    (sh("cat /proc/loadavg 2>/dev/null"):match("^(%S+ %S+ %S+)") or "?")),
  fmt("each figure the median of %d repetitions (batch: %d, serial and parallel alternating; paper: 1)",
    REPS, math.max(1, REPS // 2 + 1)),
}
local wid = { 0, 0 }
for _, r in ipairs(rows) do
  wid[1] = math.max(wid[1], #r[1])
  wid[2] = math.max(wid[2], utf8.len(r[2]) or #r[2])
end
local lines = {}
for _, h in ipairs(head) do lines[#lines + 1] = h end
lines[#lines + 1] = ""
-- padded by hand: string.format takes widths below 100 only
local function pad(x, n) return x .. (" "):rep(n - (utf8.len(x) or #x)) end
lines[#lines + 1] = fmt("| %s | %s | %s", pad("section", wid[1]), pad("figure", wid[2]), "value |")
lines[#lines + 1] = fmt("|%s|%s|---|", ("-"):rep(wid[1] + 2), ("-"):rep(wid[2] + 2))
for _, r in ipairs(rows) do
  lines[#lines + 1] = fmt("| %s | %s | %s |", pad(r[1], wid[1]), pad(r[2], wid[2]), r[3])
end
local text = table.concat(lines, "\n") .. "\n"
io.write(text)
local out = os.getenv("BENCH_OUT")
if out and out ~= "" then
  local f = assert(io.open(out, "w"))
  f:write(text)
  f:close()
end
