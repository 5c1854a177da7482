-- vehicles.lua — every library vehicle (truck.library()) on ISO 8608 level C
-- and D roads at 60 and 80 km/h, the same roads for every vehicle: DLC and nu
-- per axle, the worst kdmax, and the road wear of one pass by the fourth-power
-- law, in equivalent standard axles
--     ESAL = sum over axles of nu_a * (P_a / 80 kN)^4
-- (P_a the static axle load, nu_a = E[(F/P)^4] of vrsh-model(7), ASSESSMENT FACTORS, the dynamic
-- increase), beside the static ESAL (nu = 1) and per tonne of gross weight.
-- The quarter-truck check vehicle's one "axle" is one wheel of 49 kN.
-- usage: vrsh scenarios/vehicles.lua [DIR] [--quick] [--seeds=N] [--length=M] [--workers=N]
-- writes DIR/vehicles.txt/.csv/.json (one row per vehicle, class and speed),
-- vehicles_axles.csv (one row per axle), vehicles_esal.png/.svg and
-- vehicles_dlc.png/.svg; DIR defaults to results/vehicles
local scenario = require "vrsh.scenario"
local report = require "vrsh.report"
local fmt = string.format

local P0 = 80e3                      -- the standard axle, N (18 kip)

-- Options ----------------------------------------------------------------------

local full = { length = 500, seeds = 4, classes = { "C", "D" }, speeds = { 60, 80 } }
local quick = { length = 150, seeds = 1, classes = { "C", "D" }, speeds = { 60, 80 } }

local cfg = scenario.options("vehicles", arg, {
  full = full, quick = quick, quick_help = "a short form (150 m roads, one seed) for tests",
  numbers = { scenario.seeds(), scenario.length() } })

-- The runs -----------------------------------------------------------------------

local wall0 = scenario.now()
local vehicles = {}
for i, entry in ipairs(truck.library()) do
  local t = truck.new(entry.name)
  local s = t:static()
  local desc = t:describe()
  local g = desc.g or 9.81
  vehicles[i] = { name = entry.name, truck = t, static = s, axles = #s.axles, g = g, gross_t = s.total / g / 1000,
    description = entry.description }
end

local roads = scenario.roads(cfg)

local jobs, groups = {}, {}
for _, veh in ipairs(vehicles) do
  for _, c in ipairs(cfg.classes) do
    for _, v in ipairs(cfg.speeds) do
      local grp = { veh = veh, class = c, speed = v, first = #jobs + 1 }
      for k = 1, cfg.seeds do
        jobs[#jobs + 1] = { truck = veh.truck, road = roads[c][k], speed = v, record = false }
      end
      grp.last = #jobs
      groups[#groups + 1] = grp
    end
  end
end
print(fmt("vrsh %s: %d library vehicles on ISO 8608 %s at %s km/h, %d seed%s x %g m -> %s%s", vrsh.version or "",
  #vehicles, table.concat(cfg.classes, ", "), table.concat(cfg.speeds, ", "), cfg.seeds, cfg.seeds == 1 and "" or "s",
  cfg.length, cfg.dir, cfg.quick and " (quick form)" or ""))
local results = simulate_batch(jobs, { workers = cfg.workers, label = "vehicles" })

-- Tables -----------------------------------------------------------------------

local mean_sd = require("vrsh.sweep").mean_sd

local rows, axle_rows, maxaxles = {}, {}, 0
for _, grp in ipairs(groups) do
  local veh = grp.veh
  local row = { vehicle = veh.name, class = grp.class, speed = grp.speed, axles = veh.axles, gross_t = veh.gross_t,
    seeds = grp.last - grp.first + 1 }
  local esal, esal0, esal_runs = 0, 0, {}
  for a = 1, veh.axles do
    local P = veh.static.axles[a]
    local w = (P / P0) ^ 4
    local m = {}
    for _, key in ipairs { "dlc", "kdmax", "nu", "kdmin" } do
      local xs = {}
      for k = grp.first, grp.last do xs[#xs + 1] = results[k].axles[a][key] end
      m[key], m[key .. "_sd"] = mean_sd(xs)
    end
    for k = grp.first, grp.last do
      local j = k - grp.first + 1
      esal_runs[j] = (esal_runs[j] or 0) + results[k].axles[a].nu * w
    end
    row["dlc" .. a], row["nu" .. a] = m.dlc, m.nu
    if row.kdmax == nil or m.kdmax > row.kdmax then row.kdmax, row.kdmax_axle = m.kdmax, a end
    if row.dlc == nil or m.dlc > row.dlc then row.dlc, row.dlc_axle = m.dlc, a end
    esal, esal0 = esal + m.nu * w, esal0 + w
    axle_rows[#axle_rows + 1] = { vehicle = veh.name, class = grp.class, speed = grp.speed, axle = a,
      load_kN = P / 1000, dlc = m.dlc, dlc_sd = m.dlc_sd, kdmax = m.kdmax, kdmin = m.kdmin, nu = m.nu, nu_sd = m.nu_sd,
      esal_static = w, esal = m.nu * w }
  end
  if veh.axles > maxaxles then maxaxles = veh.axles end
  row.esal_static, row.esal = esal0, esal
  row.esal_sd = select(2, mean_sd(esal_runs))
  row.esal_per_t = esal / veh.gross_t
  row.wear = esal / esal0
  rows[#rows + 1] = row
end

local cols = { "vehicle", "class", { key = "speed", title = "km/h" }, { key = "gross_t", title = "gross t", fmt = "%.2f" } }
for a = 1, maxaxles do cols[#cols + 1] = { key = "dlc" .. a, title = "DLC" .. a, fmt = "%.4f" } end
cols[#cols + 1] = { key = "kdmax", title = "kdmax", fmt = "%.3f" }
cols[#cols + 1] = { key = "kdmax_axle", title = "at" }
for a = 1, maxaxles do cols[#cols + 1] = { key = "nu" .. a, title = "nu" .. a, fmt = "%.4f" } end
cols[#cols + 1] = { key = "esal_static", title = "ESAL static", fmt = "%.3f" }
cols[#cols + 1] = { key = "esal", title = "ESAL", fmt = "%.3f" }
cols[#cols + 1] = { key = "esal_per_t", title = "ESAL/t", fmt = "%.4f" }
cols[#cols + 1] = { key = "wear", title = "dyn/static", fmt = "%.4f" }

local title = fmt("Library vehicles on ISO 8608 roads (%d seed%s x %g m, rk4 1 ms): DLC and nu per axle, the worst kdmax\n"
  .. "(at: its axle), road wear of one pass in 80 kN standard axles (ESAL = sum nu_a (P_a/80 kN)^4, static: nu = 1),\n"
  .. "per tonne of gross weight, and the dynamic increase (dyn/static).", cfg.seeds, cfg.seeds == 1 and "" or "s", cfg.length)
local text = report.table(rows, cols, { title = title })
local lines = { text }
lines[#lines + 1] = "Vehicles (static axle loads, t):"
for _, veh in ipairs(vehicles) do
  local p = {}
  for a = 1, veh.axles do p[a] = fmt("%.2f", veh.static.axles[a] / veh.g / 1000) end
  lines[#lines + 1] = fmt("  %-10s %6.2f t  %s  (%s)", veh.name, veh.gross_t, table.concat(p, " / "), veh.description)
end
text = table.concat(lines, "\n")
print(text)
local base = cfg.dir .. "/vehicles"
report.write(base .. ".txt", text .. "\n")
local csv_cols = { "vehicle", "class", "speed", "seeds", "axles", "gross_t" }
for a = 1, maxaxles do csv_cols[#csv_cols + 1] = "dlc" .. a end
for a = 1, maxaxles do csv_cols[#csv_cols + 1] = "nu" .. a end
for _, c in ipairs { "dlc", "dlc_axle", "kdmax", "kdmax_axle", "esal_static", "esal", "esal_sd", "esal_per_t", "wear" } do
  csv_cols[#csv_cols + 1] = c
end
report.csv(rows, base .. ".csv", csv_cols)
report.csv(axle_rows, base .. "_axles.csv", { "vehicle", "class", "speed", "axle", "load_kN", "dlc", "dlc_sd", "kdmax",
  "kdmin", "nu", "nu_sd", "esal_static", "esal" })
report.json({ rows = rows, axles = axle_rows, length_m = cfg.length, seeds = cfg.seeds, quick = cfg.quick,
  standard_axle_N = P0 }, base .. ".json")

-- Plots ------------------------------------------------------------------------

local plotted0 = #scenario.plotted

-- ESAL per tonne against speed, one curve per vehicle and class
local esal_curves, by = {}, {}
for _, r in ipairs(rows) do
  local key = r.vehicle .. ", class " .. r.class
  if not by[key] then
    by[key] = { x = {}, y = {}, title = key }
    esal_curves[#esal_curves + 1] = by[key]
  end
  local c = by[key]
  c.x[#c.x + 1] = r.speed; c.y[#c.y + 1] = r.esal_per_t
end
scenario.plot(cfg, "vehicles_esal", { curves = esal_curves,
  title = "Road wear per pass and tonne (fourth-power law, 80 kN standard axle)",
  xlabel = "speed (km/h)", ylabel = "ESAL per tonne of gross weight",
  xrange = { cfg.speeds[1] - 2, cfg.speeds[#cfg.speeds] + 2 } })

-- DLC per axle on the roughest road at the highest speed, one curve per vehicle
local worst_class, top = cfg.classes[#cfg.classes], cfg.speeds[#cfg.speeds]
local curves = {}
for _, veh in ipairs(vehicles) do
  local c = { x = {}, y = {}, title = veh.name }
  for _, r in ipairs(axle_rows) do
    if r.vehicle == veh.name and r.class == worst_class and r.speed == top then
      c.x[#c.x + 1] = r.axle; c.y[#c.y + 1] = r.dlc
    end
  end
  if #c.x > 0 then curves[#curves + 1] = c end
end
scenario.plot(cfg, "vehicles_dlc", { curves = curves, title = fmt("DLC per axle, ISO 8608 class %s, %g km/h", worst_class, top),
  xlabel = "axle", ylabel = "DLC", xrange = { 0.5, maxaxles + 0.5 } })

scenario.wait()
print(fmt("\n%d plot files and the tables (txt, CSV, JSON) are in %s/ (%.1f s)", #scenario.plotted - plotted0, cfg.dir,
  scenario.now() - wall0))
return rows, axle_rows
