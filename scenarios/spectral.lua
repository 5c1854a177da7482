-- spectral.lua — where the linear answer holds: spectral DLC (spectral.dlc,
-- vrsh-model(7), LINEAR ANALYSIS) beside the time-domain DLC of simulate for
-- the paper's truck (leaf springs with friction, walking beams) and an
-- air-suspended library vehicle (tractor6), ISO classes A-E, 10-120 km/h.
-- The ratio spectral / time of the worst axle's DLC shows the two ways the
-- linear model fails: at low roughness the leaf-spring friction locks (the
-- time domain sees a stiffer vehicle), at high roughness wheels lift off and
-- stops close.  Spectral DLC is computed with friction "off" and "viscous".
-- usage: vrsh scenarios/spectral.lua [DIR] [--quick] [--seeds=N] [--length=M] [--workers=N]
-- writes DIR/spectral.txt/.csv/.json, spectral_ratio_<vehicle>.png/.svg and
-- spectral_dlc_<vehicle>.png/.svg; DIR defaults to results/spectral
local scenario = require "vrsh.scenario"
local fmt = string.format

local full = { length = 500, seeds = 4, classes = { "A", "B", "C", "D", "E" },
               speeds = { 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120 } }
local quick = { length = 150, seeds = 1, classes = { "A", "C", "E" }, speeds = { 30, 90 } }

local cfg = scenario.options("spectral", arg, {
  full = full, quick = quick, quick_help = "a short form (3 classes, 2 speeds, 150 m, one seed) for tests",
  numbers = { scenario.seeds("roads (seeds) per time-domain point"), scenario.length() } })

local vehicles = { { name = "quynh2011", truck = truck.new() }, { name = "tractor6", truck = truck.new("tractor6") } }

-- the time domain: every vehicle, class, speed and seed in one batch
local wall0 = scenario.now()
local roads = scenario.roads(cfg)
local jobs, keys = {}, {}
for vi, veh in ipairs(vehicles) do
  for _, c in ipairs(cfg.classes) do
    for _, v in ipairs(cfg.speeds) do
      for k = 1, cfg.seeds do
        jobs[#jobs + 1] = { truck = veh.truck, road = roads[c][k], speed = v, record = false }
        keys[#jobs] = { vi = vi, class = c, speed = v }
      end
    end
  end
end
local results = simulate_batch(jobs, { workers = cfg.workers })
local t_time = scenario.now() - wall0

-- the worst axle's time-domain DLC (root mean square over the seeds) and lift-off
local time, lift = {}, {}
for j, res in ipairs(results) do
  local key = keys[j]
  local id = key.vi .. "/" .. key.class .. "/" .. key.speed
  time[id] = time[id] or {}
  lift[id] = lift[id] or 0
  for a, ax in ipairs(res.axles) do
    time[id][a] = (time[id][a] or 0) + ax.dlc ^ 2 / cfg.seeds
    lift[id] = math.max(lift[id], ax.liftoff)
  end
end

-- the spectral map: one call per vehicle, class and friction model (all speeds)
local wall1 = scenario.now()
local spec = {}
for vi, veh in ipairs(vehicles) do
  for _, c in ipairs(cfg.classes) do
    for _, fr in ipairs { "off", "viscous" } do
      for i, r in ipairs(spectral.dlc(veh.truck, c, { speeds = cfg.speeds, friction = fr })) do
        spec[vi .. "/" .. c .. "/" .. cfg.speeds[i] .. "/" .. fr] = r
      end
    end
  end
end
local t_spec = scenario.now() - wall1

local rows = {}
for vi, veh in ipairs(vehicles) do
  for _, c in ipairs(cfg.classes) do
    for _, v in ipairs(cfg.speeds) do
      local id = vi .. "/" .. c .. "/" .. v
      local so, sv = spec[id .. "/off"], spec[id .. "/viscous"]
      local worst, wa = -1, 1
      for a, x in ipairs(time[id]) do if x > worst then worst, wa = x, a end end
      local td = math.sqrt(worst)
      rows[#rows + 1] = { vehicle = veh.name, class = c, speed = v, axle = wa, dlc_time = td,
        dlc_spectral = so.axles[wa].dlc, dlc_viscous = sv.axles[wa].dlc,
        ratio = so.axles[wa].dlc / td, ratio_viscous = sv.axles[wa].dlc / td, liftoff = lift[id] }
    end
  end
end
rows.columns = { "vehicle", "class", "speed", "axle", "dlc_time", "dlc_spectral", "dlc_viscous", "ratio",
  "ratio_viscous", "liftoff" }

local note = fmt("spectral DLC (friction off / viscous) against %d seeds x %g m of rk4 time history, the worst axle "
  .. "of the time domain; ratio = spectral / time", cfg.seeds, cfg.length)
scenario.save(cfg, "spectral", rows, nil, note)

for vi, veh in ipairs(vehicles) do
  for _, what in ipairs { "ratio", "dlc" } do
    local curves = {}
    for _, c in ipairs(cfg.classes) do
      local cur = { x = {}, y = {}, title = "class " .. c }
      local curt = { x = {}, y = {}, title = "class " .. c .. ", time domain", style = "points" }
      for _, r in ipairs(rows) do
        if r.vehicle == veh.name and r.class == c then
          cur.x[#cur.x + 1] = r.speed
          cur.y[#cur.y + 1] = what == "ratio" and r.ratio or r.dlc_spectral
          curt.x[#curt.x + 1], curt.y[#curt.y + 1] = r.speed, r.dlc_time
        end
      end
      curves[#curves + 1] = cur
      if what == "dlc" then curves[#curves + 1] = curt end
    end
    scenario.plot(cfg, fmt("spectral_%s_%s", what, veh.name), {
      curves = curves, style = "linespoints", xlabel = "speed (km/h)",
      ylabel = what == "ratio" and "spectral / time-domain DLC (worst axle)" or "DLC (worst axle)",
      hlines = what == "ratio" and { { y = 1, title = "equal" } } or nil,
      title = fmt("%s: %s", veh.name, what == "ratio" and "where the linear DLC holds (friction off)"
        or "spectral (lines) and time-domain (points) DLC") })
  end
end

scenario.wait()

print(fmt("\ntime domain: %d runs in %.2f s; spectral: %d maps in %.3f s; results in %s/", #jobs, t_time,
  #vehicles * #cfg.classes * 2, t_spec, cfg.dir))
