-- sweep.lua — parameter sweeps and the safe-speed search (require
-- "vrsh.sweep", global `sweep`).  Lua only describes the jobs and collects
-- the results: the simulations run in C on worker threads (simulate_batch),
-- sharing the trucks and roads read-only.  Results are row tables (one row
-- per truck or multiplier x road x speed, seeds averaged) that report.* and
-- plot.curves take directly.
local M = {}

local fmt = string.format

-- the assessment factors (vrsh-model(7)) of every axle; for the first two lower is worse
M.metrics = { "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" }
local lower_worse = { kdmin = true, kd_p05 = true }
local susp_metrics = { "bumpstop", "max_compression" }

-- helpers --------------------------------------------------------------------

-- the column of metric m for axle or wheel `which` (2, "2L"): dlc2, kdmin2L;
-- a metric whose name ends in a digit gets "_" first, so kd_p05_2 is the
-- 5th percentile on axle 2, not "percentile 0.52"
local function column(m, which)
  return m:match("%d$") and (m .. "_" .. which) or (m .. which)
end
M.column = column

local suggest = require "vrsh.suggest"

local function check_options(fname, o, known)
  for k in pairs(o) do
    if type(k) ~= "string" or not known[k] then
      error(fmt("%s: unknown option '%s' (did you mean '%s'?)", fname, tostring(k), suggest(k, known)), 3)
    end
  end
end

local function numlist(fname, name, v, positive)
  if type(v) == "number" then v = { v } end
  if type(v) ~= "table" or #v == 0 then
    error(fmt("%s: option '%s' must be a non-empty list of numbers (got %s)", fname, name, type(v)), 3)
  end
  for i, x in ipairs(v) do
    if type(x) ~= "number" or x ~= x or x == math.huge or x == -math.huge or (positive and x <= 0) then
      error(fmt("%s: option '%s'[%d] must be a %snumber (got %s)", fname, name, i,
        positive and "finite positive " or "finite ", tostring(x)), 3)
    end
  end
  return v
end

local function copy(t) local c = {} for k, v in pairs(t or {}) do c[k] = v end return c end

local function mean_sd(xs)
  local n, s = #xs, 0
  for i = 1, n do s = s + xs[i] end
  local m = s / n
  if n < 2 then return m, 0.0 end
  local q = 0
  for i = 1, n do q = q + (xs[i] - m) ^ 2 end
  return m, math.sqrt(q / (n - 1))
end
M.mean_sd = mean_sd

-- run a list of jobs {truck=, road=, speed=, ...} -> results, in order
-- A job's error is the sweep's: "sweep.run: simulate_batch: job 3: ...", without
-- this file's position in front; "interrupted" passes unchanged.
local function run_jobs(jobs, o, label, fname)
  local ok, res = pcall(simulate_batch, jobs, { workers = o.workers, progress = o.progress, quiet = o.quiet, label = label })
  if ok then return res end
  local msg = tostring(res)
  if msg == "interrupted" or msg:find(": interrupted$") then error("interrupted", 0) end
  error(fname .. ": " .. (msg:gsub("^[^:\n]*%.lua:%d+: ", "")), 0)
end

-- roads: one per (road spec, seed); spec = class letter, road.iso8608 options, or a road
local function make_roads(fname, o)
  local specs = {}
  local base = o.road or {}
  if type(base) ~= "table" then error(fmt("%s: option 'road' must be a table of road.iso8608 options", fname), 3) end
  if o.roads ~= nil then
    if type(o.roads) ~= "table" or #o.roads == 0 then
      error(fmt("%s: option 'roads' must be a non-empty list of roads", fname), 3)
    end
    if o.classes ~= nil then error(fmt("%s: give 'classes' or 'roads', not both", fname), 3) end
    for i, r in ipairs(o.roads) do
      local lab = "road " .. i
      if type(r) == "table" then lab = r.label or lab; r = r.road or r[1] end
      if type(r) ~= "userdata" then
        error(fmt("%s: option 'roads'[%d] must be a road or {road, label=} (got %s)", fname, i, type(r)), 3)
      end
      specs[i] = { label = lab, roads = { r }, seeds = { 0 } }
    end
    return specs
  end
  local classes = o.classes or { "C" }
  if type(classes) == "string" then classes = { classes } end
  if type(classes) ~= "table" or #classes == 0 then
    error(fmt("%s: option 'classes' must be a list of ISO 8608 classes (\"A\"..\"H\") or road.iso8608 option tables", fname), 3)
  end
  local seeds = o.seeds or { 1 }
  if math.type(seeds) == "integer" then
    if seeds < 1 then error(fmt("%s: option 'seeds' must be >= 1 (got %d)", fname, seeds), 3) end
    local n = seeds; seeds = {}
    for i = 1, n do seeds[i] = i end
  end
  seeds = numlist(fname, "seeds", seeds)
  local iso = road and road.iso8608
  if type(iso) ~= "function" then error(fmt("%s: road.iso8608 is not available in this build", fname), 3) end
  for i, c in ipairs(classes) do
    local ro = copy(base)
    local lab
    if type(c) == "string" then ro.class = c; lab = c
    elseif type(c) == "table" then
      for k, v in pairs(c) do if k ~= "label" then ro[k] = v end end
      lab = c.label or c.class or (c.Gd0 and fmt("Gd0=%g", c.Gd0)) or ("road " .. i)
    else
      error(fmt("%s: option 'classes'[%d] must be a class letter or a table of road.iso8608 options (got %s)",
        fname, i, type(c)), 3)
    end
    local spec = { label = lab, roads = {}, seeds = seeds }
    for s, seed in ipairs(seeds) do
      local ros = copy(ro); ros.seed = seed
      local ok, r = pcall(iso, ros)
      if not ok then error(fmt("%s: road %s, seed %s: %s", fname, lab, tostring(seed), tostring(r)), 3) end
      spec.roads[s] = r
    end
    specs[i] = spec
  end
  return specs
end

-- vehicles: {truck=, label=, family=, multiplier=}
local function make_vehicles(fname, o)
  local out = {}
  if o.trucks ~= nil and o.multipliers ~= nil then
    error(fmt("%s: give 'trucks' or 'multipliers', not both", fname), 3)
  end
  if o.trucks ~= nil then
    if type(o.trucks) ~= "table" or #o.trucks == 0 then
      error(fmt("%s: option 'trucks' must be a non-empty list of trucks", fname), 3)
    end
    for i, t in ipairs(o.trucks) do
      out[i] = { truck = t, index = i, label = (o.labels and o.labels[i]) or ("truck " .. i) }
    end
    return out
  end
  local base = o.truck or truck.new()
  if o.multipliers ~= nil then
    if type(o.multipliers) ~= "table" or next(o.multipliers) == nil then
      error(fmt("%s: option 'multipliers' must be a table {FAMILY = {f1, f2, ...}} (e.g. {KT = {0.5, 1, 2}})", fname), 3)
    end
    local fams = {}
    for fam in pairs(o.multipliers) do
      if type(fam) ~= "string" then error(fmt("%s: option 'multipliers' keys must be family names", fname), 3) end
      fams[#fams + 1] = fam
    end
    table.sort(fams)
    for _, fam in ipairs(fams) do
      for _, f in ipairs(numlist(fname, "multipliers." .. fam, o.multipliers[fam], true)) do
        local ok, t = pcall(base.scale, base, { [fam] = f })
        if not ok then error(fmt("%s: multiplier %s = %s: %s", fname, fam, tostring(f), tostring(t)), 3) end
        out[#out + 1] = { truck = t, index = #out + 1, family = fam, multiplier = f, label = fmt("%s x%g", fam, f) }
      end
    end
    return out
  end
  out[1] = { truck = base, index = 1, label = o.label or "truck" }
  return out
end

-- one row from the results of the seeds of one (vehicle, road spec, speed)
local function aggregate(row, results, wheels)
  local n = #results
  local axles, susp, wh = {}, {}, {}
  for s = 1, n do
    axles[s] = results[s].axles
    susp[s] = results[s].suspension
    if wheels then wh[s] = results[s].wheels end
  end
  -- the vehicle's own axles, wheels and suspension links (any layout)
  local naxle = #axles[1]
  local wheel_names, susp_names = {}, {}
  -- (results without names, as test stand-ins make, get the paper's 1L 1R 2L ...)
  local function pairname(i) return fmt("%d%s", (i + 1) // 2, i % 2 == 1 and "L" or "R") end
  for w, x in ipairs(results[1].wheels or {}) do wheel_names[w] = x.name or pairname(w) end
  for k, x in ipairs(susp[1] or {}) do susp_names[k] = x.name or pairname(k) end
  row.seeds = n
  row.axles = naxle
  for a = 1, naxle do row["Fs" .. a] = axles[1][a].Fs end
  for _, m in ipairs(M.metrics) do
    local worst, wsd, wa
    for a = 1, naxle do
      local xs = {}
      for s = 1, n do xs[s] = axles[s][a][m] end
      local mu, sd = mean_sd(xs)
      row[column(m, a)], row[column(m, a) .. "_sd"] = mu, sd
      if worst == nil or (lower_worse[m] and mu < worst) or (not lower_worse[m] and mu > worst) then
        worst, wsd, wa = mu, sd, a
      end
    end
    row[m], row[m .. "_sd"], row[m .. "_axle"] = worst, wsd, wa
    if wheels then
      for w, name in ipairs(wheel_names) do
        local xs = {}
        for s = 1, n do xs[s] = wh[s][w][m] end
        row[column(m, name)], row[column(m, name) .. "_sd"] = mean_sd(xs)
      end
    end
  end
  for _, m in ipairs(susp_metrics) do
    local worst, wsd
    for k, name in ipairs(susp_names) do
      local xs = {}
      for s = 1, n do xs[s] = susp[s][k][m] end
      local mu, sd = mean_sd(xs)
      if wheels then row[column(m, name)], row[column(m, name) .. "_sd"] = mu, sd end
      if worst == nil or mu > worst then worst, wsd = mu, sd end
    end
    -- a vehicle without bump stops or clearances never touches one
    row[m], row[m .. "_sd"] = worst or 0, wsd or 0
  end
  return row
end

local function check_sim(fname, sim)
  if sim ~= nil and type(sim) ~= "table" then
    error(fmt("%s: option 'sim' must be a table of simulate options (got %s)", fname, type(sim)), 3)
  end
  for _, k in ipairs { "speed", "truck", "road" } do
    if sim and sim[k] ~= nil then
      error(fmt("%s: option 'sim' must not set '%s' (the sweep sets it)", fname, k), 3)
    end
  end
end

local collect   -- defined below M.run
local run_known = { truck = 1, trucks = 1, labels = 1, label = 1, multipliers = 1, classes = 1, roads = 1,
  seeds = 1, speeds = 1, road = 1, sim = 1, workers = 1, quiet = 1, progress = 1, wheels = 1, keep = 1 }

-- sweep.run{...} -> rows (see man vrsh-lua, sweep.run)
function M.run(o)
  local fname = "sweep.run"
  if type(o) ~= "table" then error(fmt("%s: argument must be a table of options (got %s)", fname, type(o)), 2) end
  check_options(fname, o, run_known)
  if o.speeds == nil then error(fmt("%s: option 'speeds' (km/h) is required", fname), 2) end
  local speeds = numlist(fname, "speeds", o.speeds, true)
  check_sim(fname, o.sim)
  return collect(o, make_vehicles(fname, o), make_roads(fname, o), speeds, fname)
end

-- the jobs of vehicles x road specs (x seeds) x speeds, and the groups of
-- jobs (the seeds of one point) that make one row each
local function plan(o, vehicles, specs, speeds)
  local jobs, groups = {}, {}
  for _, veh in ipairs(vehicles) do
    for _, spec in ipairs(specs) do
      for _, v in ipairs(speeds) do
        local g = { veh = veh, spec = spec, speed = v, first = #jobs + 1 }
        for s = 1, #spec.roads do
          local j = copy(o.sim)
          if j.record == nil then j.record = false end
          j.truck, j.road, j.speed = veh.truck, spec.roads[s], v
          jobs[#jobs + 1] = j
        end
        g.last = #jobs
        groups[#groups + 1] = g
      end
    end
  end
  return jobs, groups
end

-- the rows of the groups, seeds averaged; results[k] is job k's (offset: where
-- the groups' jobs start in results, when several plans ran in one batch)
local function rows_of(o, groups, results, offset)
  offset = offset or 0
  local rows = {}
  for i, g in ipairs(groups) do
    local res = {}
    for k = g.first, g.last do res[#res + 1] = results[offset + k] end
    local row = { truck = g.veh.index, label = g.veh.label, family = g.veh.family, multiplier = g.veh.multiplier,
                  class = g.spec.label, speed = g.speed }
    aggregate(row, res, o.wheels)
    if o.keep then row.results = res end
    rows[i] = row
  end
  local first = o.multipliers and { "family", "multiplier" } or o.trucks and { "label" } or {}
  local cols = {}
  for _, c in ipairs(first) do cols[#cols + 1] = c end
  for _, c in ipairs { "class", "speed", "seeds", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "liftoff", "bumpstop" } do
    cols[#cols + 1] = c
  end
  rows.columns = cols   -- display order for report.*; not data (report.json leaves it out)
  return rows
end

-- the jobs of vehicles x road specs (x seeds) x speeds, run and averaged
collect = function(o, vehicles, specs, speeds, fname)
  local jobs, groups = plan(o, vehicles, specs, speeds)
  return rows_of(o, groups, run_jobs(jobs, o, "sweep", fname))
end

-- safe speed -------------------------------------------------------------------

local limit_names = { dlc = 1, kdmin = 1, kdmax = 1, kdmax_peak = 1, nu = 1, kd_p05 = 1, kd_p95 = 1, liftoff = 1,
  bumpstop = 1, max_compression = 1 }

-- which limit does a row break? nil when all hold on every axle
local function violation(row, limits)
  local names = {}
  for k in pairs(limits) do names[#names + 1] = k end
  table.sort(names)
  for _, m in ipairs(names) do
    local lim = limits[m]
    if m == "bumpstop" or m == "max_compression" then
      if row[m] > lim then return fmt("%s %.4g > %g", m, row[m], lim) end
    else
      for a = 1, row.axles do
        local x = row[column(m, a)]
        if x ~= x then return fmt("%s on axle %d is nan", m, a) end
        if lower_worse[m] and x < lim then return fmt("%s %.4g < %g on axle %d", m, x, lim, a) end
        if not lower_worse[m] and x > lim then return fmt("%s %.4g > %g on axle %d", m, x, lim, a) end
      end
    end
  end
  return nil
end

local safe_known = { truck = 1, class = 1, road = 1, seeds = 1, sim = 1, limits = 1, accept = 1, range = 1, tol = 1, scan = 1,
  known = 1, workers = 1, quiet = 1, progress = 1 }

-- a string equal for two searches exactly when they run the same simulations:
-- the truck (by identity), the class, the road options, the seeds and the
-- simulate options (plain tables by content, keys sorted)
local function identity(v)
  if type(v) == "string" then return fmt("%q", v) end
  if type(v) == "number" then return fmt("%.17g", v) end
  if type(v) ~= "table" or getmetatable(v) ~= nil then return tostring(v) end
  local keys = {}
  for k in pairs(v) do keys[#keys + 1] = k end
  table.sort(keys, function(a, b) return identity(a) < identity(b) end)
  local parts = {}
  for i, k in ipairs(keys) do parts[i] = identity(k) .. "=" .. identity(v[k]) end
  return "{" .. table.concat(parts, ",") .. "}"
end

-- one search's options, checked (messages start with fname), and what it
-- runs: its grid, its roads (made once per identity: roads[key]) and truck
local function safe_setup(fname, o, roads)
  if type(o) ~= "table" then error(fmt("%s: argument must be a table of options (got %s)", fname, type(o)), 0) end
  check_options(fname, o, safe_known)
  if o.accept ~= nil and type(o.accept) ~= "function" then
    error(fmt("%s: option 'accept' must be a function(row) -> ok, why (got %s)", fname, type(o.accept)), 0)
  end
  local limits = o.limits or (o.accept and {} or { kdmin = 0.5, kdmax = 1.5 })
  if type(limits) ~= "table" or (next(limits) == nil and not o.accept) then
    error(fmt("%s: option 'limits' must be a table like {kdmin = 0.5, kdmax = 1.5}", fname), 0)
  end
  for k, v in pairs(limits) do
    if not limit_names[k] then
      error(fmt("%s: unknown limit '%s' (did you mean '%s'?)", fname, tostring(k), suggest(k, limit_names)), 0)
    end
    if type(v) ~= "number" or v ~= v then
      error(fmt("%s: limit '%s' must be a number (got %s)", fname, k, tostring(v)), 0)
    end
  end
  local list = type(o.scan) == "table" and o.scan or nil
  if list then
    local good = #list >= 2
    for i, v in ipairs(list) do
      if type(v) ~= "number" or not (v > 0) or (i > 1 and not (v > list[i - 1])) then good = false end
    end
    if not good then
      error(fmt("%s: option 'scan' as a list must hold two or more ascending speeds in km/h", fname), 0)
    end
  end
  local range = o.range or (list and { list[1], list[#list] }) or { 10, 120 }
  if type(range) ~= "table" or type(range[1]) ~= "number" or type(range[2]) ~= "number"
     or not (range[1] > 0) or not (range[2] > range[1]) or not (range[2] <= 300) then
    error(fmt("%s: option 'range' must be {lo, hi} in km/h with 0 < lo < hi <= 300", fname), 0)
  end
  if list and (list[1] ~= range[1] or list[#list] ~= range[2]) then
    error(fmt("%s: option 'range' must be the first and last speed of the list 'scan' ({%g, %g}), or not given", fname,
      list[1], list[#list]), 0)
  end
  local tol = o.tol or 1
  if type(tol) ~= "number" or not (tol > 0) then
    error(fmt("%s: option 'tol' must be > 0 km/h (got %s)", fname, tostring(tol)), 0)
  end
  if o.scan ~= nil and not list and (type(o.scan) ~= "number" or not (o.scan >= tol) or o.scan > range[2] - range[1]) then
    error(fmt("%s: option 'scan' must be a step in km/h between 'tol' and the width of 'range', or a list of speeds "
      .. "(got %s)", fname, tostring(o.scan)), 0)
  end
  check_sim(fname, o.sim)
  if o.class ~= nil and type(o.class) ~= "string" and type(o.class) ~= "table" then
    error(fmt("%s: option 'class' must be a class letter or a table of road.iso8608 options", fname), 0)
  end
  if o.known ~= nil then
    if type(o.known) ~= "table" then error(fmt("%s: option 'known' must be a list of sweep rows", fname), 0) end
    for i, r in ipairs(o.known) do
      if type(r) ~= "table" or type(r.speed) ~= "number" then
        error(fmt("%s: option 'known'[%d] must be a sweep row (a table with 'speed')", fname, i), 0)
      end
    end
  end
  local grid
  if list then
    grid = copy(list)
  elseif o.scan then
    grid = {}
    local v = range[1]
    while v < range[2] - 1e-9 do grid[#grid + 1] = v; v = v + o.scan end
    grid[#grid + 1] = range[2]
  end
  local t = o.truck or truck.new()
  local key = identity { t, o.class or "C", o.road or {}, o.seeds or 4, o.sim or {} }
  -- the roads are generated once and reused at every speed
  roads[key] = roads[key] or make_roads(fname, { classes = { o.class or "C" }, road = o.road, seeds = o.seeds or 4 })
  return { o = o, fname = fname, limits = limits, range = range, tol = tol, grid = grid, key = key, specs = roads[key],
           vehicles = { { truck = t, index = 1, label = "truck" } } }
end

-- one search (run as a coroutine by run_searches): eval(speeds) yields the
-- speeds it has no row for yet and is resumed with their rows.
-- The safe speed is the highest speed below which every speed holds: with a
-- grid ('scan'), the bisection runs between the lowest grid speed at which a
-- limit fails and the grid speed below it, so a band that holds again
-- higher up (the factors dip near 50 km/h) never raises it.
local function safe_search(s)
  local o, fname = s.o, s.fname
  local rows_at, evaluated = {}, {}
  local function judge(row)
    row.why = violation(row, s.limits)
    if row.why == nil and o.accept then
      local ok, good, why = pcall(o.accept, row)
      if not ok then error(fmt("%s: option 'accept' failed at %g km/h: %s", fname, row.speed, tostring(good)), 0) end
      if not good then row.why = why and tostring(why) or "rejected by 'accept'" end
    end
    row.ok = row.why == nil
    rows_at[row.speed] = row
    evaluated[#evaluated + 1] = row
  end
  local function eval(speeds)
    local need, seen = {}, {}
    for _, v in ipairs(speeds) do
      if not rows_at[v] and not seen[v] then need[#need + 1] = v; seen[v] = true end
    end
    if #need > 0 then for _, row in ipairs(coroutine.yield(need)) do judge(row) end end
  end
  local function row_at(v) return rows_at[v] end
  local lo, hi = s.range[1], s.range[2]
  local tol = s.tol
  local info = { limits = s.limits, range = { lo, hi }, tol = tol, evaluated = evaluated, class = s.specs[1].label,
                 scan = o.scan or nil }
  local function sorted() table.sort(evaluated, function(a, b) return a.speed < b.speed end) end
  local function top()
    info.speed, info.note = hi, "every limit holds up to the top of the range"
    sorted()
    return hi, info
  end
  local function none()
    info.limited_by, info.fails_at = row_at(lo).why, lo
    info.note = "a limit is broken already at the bottom of the range: " .. row_at(lo).why
    sorted()
    return nil, info
  end
  if s.grid then
    eval(s.grid)
    local first
    for i, v in ipairs(s.grid) do if not row_at(v).ok then first = i; break end end
    if first == nil then return top() end
    if first == 1 then return none() end
    for i = first + 1, #s.grid do
      if row_at(s.grid[i]).ok then info.holds_again = s.grid[i]; break end
    end
    lo, hi = s.grid[first - 1], s.grid[first]
  else
    eval { lo, hi }
    if row_at(hi).ok then return top() end
    if not row_at(lo).ok then return none() end
  end
  while hi - lo > tol do
    local mid = lo + (hi - lo) / 2
    if tol >= 1 and math.floor(tol) == tol then mid = math.floor(mid / tol) * tol end
    if mid <= lo then mid = lo + tol end
    if mid >= hi then break end
    eval { mid }
    if row_at(mid).ok then lo = mid else hi = mid end
  end
  info.speed, info.limited_by, info.fails_at = lo, row_at(hi).why, hi
  info.note = fmt("limits hold at %g km/h and fail at %g km/h (%s)", lo, hi, row_at(hi).why)
  sorted()
  return lo, info
end

-- the searches (from safe_setup) stepped together: each step gathers the
-- speeds every unfinished search asks for and runs them as one batch (a speed
-- that searches of one identity ask for runs once, and is run at most once
-- per call); each search gets rows of its own (copies), so what it marks
-- (ok, why) is its own.  Sets s.speed and s.info.
local function run_searches(searches, o, label, fname)
  local cache = {}   -- cache[key][speed] = the row as computed or given in 'known'
  for _, s in ipairs(searches) do
    local c = cache[s.key] or {}
    cache[s.key] = c
    local spec = s.specs[1]
    for _, r in ipairs(s.o.known or {}) do
      if r.class == spec.label and r.seeds == #spec.roads and c[r.speed] == nil then c[r.speed] = r end
    end
  end
  local function resume(s, arg)
    local ok, a, b = coroutine.resume(s.co, arg)
    if not ok then error(a, 0) end
    if coroutine.status(s.co) == "dead" then s.need, s.speed, s.info = nil, a, b else s.need = a end
  end
  for _, s in ipairs(searches) do
    s.co = coroutine.create(safe_search)
    resume(s, s)
  end
  while true do
    local jobs, plans, planned = {}, {}, {}
    for _, s in ipairs(searches) do
      for _, v in ipairs(s.need or {}) do
        local id = s.key .. "@" .. fmt("%.17g", v)
        if cache[s.key][v] == nil and not planned[id] then
          local j, groups = plan(s.o, s.vehicles, s.specs, { v })
          plans[#plans + 1] = { s = s, speed = v, groups = groups, offset = #jobs }
          for _, job in ipairs(j) do jobs[#jobs + 1] = job end
          planned[id] = true
        end
      end
    end
    if #jobs > 0 then
      local results = run_jobs(jobs, o, label, fname)
      for _, p in ipairs(plans) do cache[p.s.key][p.speed] = rows_of(p.s.o, p.groups, results, p.offset)[1] end
    end
    local waiting = false
    for _, s in ipairs(searches) do
      if s.need then
        local rows = {}
        for i, v in ipairs(s.need) do rows[i] = copy(cache[s.key][v]) end
        waiting = true
        resume(s, rows)
      end
    end
    if not waiting then return end
  end
end

-- a search's bad option is its caller's error, raised at the caller's line
local function setup_at_caller(...)
  local ok, s = pcall(safe_setup, ...)
  if not ok then error((tostring(s):gsub("^[^:\n]*:%d+: ", "")), 3) end
  return s
end

-- sweep.safe_speed{truck=, class=, ...} -> speed (km/h) or nil, info
function M.safe_speed(o)
  local s = setup_at_caller("sweep.safe_speed", o, {})
  run_searches({ s }, o, "sweep", "sweep.safe_speed")
  return s.speed, s.info
end

-- sweep.safe_speeds{search, search, ..., OPTION = default, ...} -> infos: the
-- searches of sweep.safe_speed stepped together, one batch per step;
-- infos[i] is what sweep.safe_speed returns as info for search i (speed:
-- info.speed)
local call_only = { workers = 1, quiet = 1, progress = 1 }
function M.safe_speeds(o)
  local fname = "sweep.safe_speeds"
  if type(o) ~= "table" then error(fmt("%s: argument must be a table of searches (got %s)", fname, type(o)), 2) end
  local defaults = {}
  for k, v in pairs(o) do
    if math.type(k) ~= "integer" then
      if type(k) ~= "string" or not safe_known[k] then
        error(fmt("%s: unknown option '%s' (did you mean '%s'?)", fname, tostring(k), suggest(k, safe_known)), 2)
      end
      if not call_only[k] then defaults[k] = v end
    elseif k < 1 or k > #o then
      error(fmt("%s: the searches must be a list 1..n (index %d)", fname, k), 2)
    end
  end
  if #o == 0 then error(fmt("%s: give one or more searches (tables of sweep.safe_speed options)", fname), 2) end
  local shared = defaults.truck
  local searches, roads = {}, {}
  for i, so in ipairs(o) do
    local sname = fmt("%s: search %d", fname, i)
    if type(so) ~= "table" then error(fmt("%s must be a table of sweep.safe_speed options (got %s)", sname, type(so)), 2) end
    local merged = copy(defaults)
    for k, v in pairs(so) do
      if call_only[k] then error(fmt("%s: option '%s' is one of the call, not of a search", sname, k), 2) end
      merged[k] = v
    end
    if merged.truck == nil then
      shared = shared or truck.new()   -- one default truck: searches of one road share their runs
      merged.truck = shared
    end
    searches[i] = setup_at_caller(sname, merged, roads)
  end
  run_searches(searches, o, "safe speeds", fname)
  local infos = {}
  for i, s in ipairs(searches) do infos[i] = s.info end
  return infos
end

-- sweep.crossing(rows, x, y, level [, where [, direction]]) -> x, "up" or
-- "down": the first x (rows sorted by x) at which column y passes level,
-- linearly interpolated, or nil.  "up" is from below level to at or above it,
-- "down" the reverse; direction keeps only one kind (default: either).  The
-- first row is never a crossing (a curve that starts above the level has no
-- rising crossing until it has fallen below it); a NaN breaks the curve.
local directions = { up = true, down = true }
function M.crossing(rows, x, y, level, where, direction)
  local fname = "sweep.crossing"
  if type(rows) ~= "table" then error(fmt("%s: argument 'rows' must be a row table (got %s)", fname, type(rows)), 2) end
  if type(x) ~= "string" or type(y) ~= "string" then
    error(fmt("%s: arguments 'x' and 'y' must be column names", fname), 2)
  end
  if type(level) ~= "number" or level ~= level then
    error(fmt("%s: argument 'level' must be a number (got %s)", fname, tostring(level)), 2)
  end
  if where ~= nil and type(where) ~= "table" then
    error(fmt("%s: argument 'where' must be a table of column = value (got %s)", fname, type(where)), 2)
  end
  if direction ~= nil and not directions[direction] then
    error(fmt("%s: argument 'direction' must be \"up\" or \"down\" (got %s)", fname, tostring(direction)), 2)
  end
  local pts = {}
  for i, r in ipairs(rows) do
    local keep = true
    for k, v in pairs(where or {}) do if r[k] ~= v then keep = false end end
    if keep then
      if type(r[x]) ~= "number" or type(r[y]) ~= "number" then
        error(fmt("%s: row %d has no numeric '%s' and '%s'", fname, i, x, y), 2)
      end
      pts[#pts + 1] = r
    end
  end
  table.sort(pts, function(a, b) return a[x] < b[x] end)
  for i = 2, #pts do
    local y0, y1 = pts[i - 1][y], pts[i][y]
    if y0 == y0 and y1 == y1 and (y0 < level) ~= (y1 < level) then
      local dir = y0 < level and "up" or "down"
      if direction == nil or direction == dir then
        local x0, x1 = pts[i - 1][x], pts[i][x]
        if y1 == level then return x1, dir end
        if y0 == level then return x0, dir end
        return x0 + (level - y0) * (x1 - x0) / (y1 - y0), dir
      end
    end
  end
  return nil
end

return M
