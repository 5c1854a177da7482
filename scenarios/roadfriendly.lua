-- roadfriendly.lua — the road-friendly suspension test of Directive
-- 96/53/EC, Annex II (t:roadfriendly, vrsh-model(7), ROAD-FRIENDLY TEST) on
-- every library vehicle, and what passing it is worth on the road: the
-- paper's truck (leaf springs with friction) beside an air-suspended variant
-- of it built from its description (friction removed, its drive and trailer
-- groups tuned to bounce at about 1.5 Hz with zeta about 0.25), both on ISO
-- levels B-D at 50-90 km/h: DLC, kdmax and nu per axle.
-- usage: vrsh scenarios/roadfriendly.lua [DIR] [--quick] [--seeds=N] [--length=M] [--workers=N]
-- writes DIR/roadfriendly_certificates.txt, roadfriendly.txt/.csv/.json,
-- roadfriendly_dlc.png/.svg and roadfriendly_transient.png; DIR defaults to
-- results/roadfriendly
local scenario = require "vrsh.scenario"
local report = require "vrsh.report"
local plot = require "vrsh.plot"
local fmt = string.format

local full = { length = 500, seeds = 4, classes = { "B", "C", "D" }, speeds = { 50, 60, 70, 80, 90 } }
local quick = { length = 150, seeds = 1, classes = { "C" }, speeds = { 60, 90 } }

local cfg = scenario.options("roadfriendly", arg, {
  full = full, quick = quick, quick_help = "a short form (one class, two speeds, 150 m, one seed) for tests",
  numbers = { scenario.seeds(), scenario.length() } })
local wall0 = scenario.now()

-- the air-suspended variant of the paper's truck: no friction; the links of
-- groups 2 and 3 scaled (stiffness for a 1.5 Hz bounce of the drive group,
-- damping for zeta 0.25) -- the same scale on the trailer's links
local function variant(ks, cs)
  local d = truck.new():describe()
  d.name = "quynh2011-air"
  for _, l in ipairs(d.links) do
    l.mu = nil
    if l.name:match("^[23][LR]$") then l.k = l.k * ks; l.c = l.c * cs end
  end
  return truck.build(d)
end
local function bisect(f, lo, hi, want)
  for _ = 1, 30 do
    local mid = math.sqrt(lo * hi)
    if f(mid) < want then lo = mid else hi = mid end
  end
  return math.sqrt(lo * hi)
end
local drive = { group = { 2, 3 }, method = "drop" }
local ks = bisect(function(s) return variant(s, 1):roadfriendly(drive).frequency end, 0.05, 5, 1.5)
local cs = bisect(function(s) return variant(ks, s):roadfriendly(drive).damping end, 0.05, 20, 0.25)
local air = variant(ks, cs)

-- certificates: every library vehicle (its default group) and both paper trucks' drive group
local certs, lines = {}, {}
local function certify(label, t, o)
  local r = t:roadfriendly(o)
  certs[#certs + 1] = { vehicle = label, group = table.concat(r.group, "+"), method = r.method,
    frequency = r.frequency, damping = r.damping, damping_logdec = r.damping_logdec,
    no_dampers = r.damping_no_dampers, passes = r.passes and "yes" or "no" }
  lines[#lines + 1] = tostring(r)
  return r
end
for _, v in ipairs(truck.library()) do certify(v.name, truck.new(v.name), { method = "drop" }) end
local leaf = certify("quynh2011, drive group", truck.new(), drive)
local airc = certify("quynh2011-air, drive group", air, drive)
certs.columns = { "vehicle", "group", "method", "frequency", "damping", "damping_logdec", "no_dampers", "passes" }
report.write(cfg.dir .. "/roadfriendly_certificates.txt", table.concat(lines, "\n\n") .. "\n")
print(report.table(certs, certs.columns, { title = "Road-friendly test (Directive 96/53/EC, Annex II), drop method" }))
print()

-- the two paper trucks on the road
local rows = sweep.run { trucks = { truck.new(), air }, labels = { "leaf (paper)", "air variant" },
  classes = cfg.classes, speeds = cfg.speeds, seeds = cfg.seeds, road = { length = cfg.length },
  workers = cfg.workers, progress = false }
local cols = { "label", "class", "speed" }
for a = 1, 5 do cols[#cols + 1] = "dlc" .. a end
for _, c in ipairs { "kdmax", "nu" } do cols[#cols + 1] = c end
for a = 1, 5 do cols[#cols + 1] = "nu" .. a end
rows.columns = cols
scenario.save(cfg, "roadfriendly", rows, cols, fmt("The paper's truck (leaf) and its air variant (%s Hz, D %.3f on the drive group): "
  .. "DLC and nu per axle, worst kdmax, %d seeds x %g m", fmt("%.2f", airc.frequency), airc.damping, cfg.seeds, cfg.length))

local curves = {}
for _, lab in ipairs { "leaf (paper)", "air variant" } do
  for _, c in ipairs(cfg.classes) do
    local cur = { x = {}, y = {}, title = fmt("%s, class %s", lab, c) }
    for _, r in ipairs(rows) do
      if r.label == lab and r.class == c then cur.x[#cur.x + 1] = r.speed; cur.y[#cur.y + 1] = 0.5 * (r.dlc2 + r.dlc3) end
    end
    curves[#curves + 1] = cur
  end
end
scenario.plot(cfg, "roadfriendly_dlc", { curves = curves, xlabel = "speed (km/h)", ylabel = "DLC, drive axles 2-3 (mean)",
  title = "Does passing the road-friendly test lower the drive-axle loads?" })
scenario.wait()
local okp = pcall(plot.roadfriendly, airc, { file = cfg.dir .. "/roadfriendly_transient.png", size = { 900, 560 } })
if okp then scenario.plotted[#scenario.plotted + 1] = cfg.dir .. "/roadfriendly_transient.png" end

-- the conclusion, in numbers: the change of the drive axles' DLC and nu
local sum = { dlc = 0, nu = 0, n = 0, worst = -math.huge, best = math.huge }
for _, r in ipairs(rows) do
  if r.label == "leaf (paper)" then
    for _, q in ipairs(rows) do
      if q.label == "air variant" and q.class == r.class and q.speed == r.speed then
        local dl, da = 0.5 * (r.dlc2 + r.dlc3), 0.5 * (q.dlc2 + q.dlc3)
        local ch = da / dl - 1
        sum.dlc = sum.dlc + ch
        sum.nu = sum.nu + (0.5 * (q.nu2 + q.nu3)) / (0.5 * (r.nu2 + r.nu3)) - 1
        sum.n = sum.n + 1
        sum.worst, sum.best = math.max(sum.worst, ch), math.min(sum.best, ch)
      end
    end
  end
end
print(fmt("Conclusion: the paper's leaf-sprung truck %s the test on its drive group (f %.2f Hz, D %.3f, without dampers %.3f);"
  .. "\nthe air variant %s it (f %.2f Hz, D %.3f, without dampers %.3f). On classes %s at %d-%d km/h the air variant's drive-axle"
  .. "\nDLC is %+.0f %% on average (from %+.0f %% to %+.0f %%) and its 4th-power factor nu %+.1f %%.",
  leaf.passes and "passes" or "fails", leaf.frequency or 0, leaf.damping or 0, leaf.damping_no_dampers or 0,
  airc.passes and "passes" or "fails", airc.frequency or 0, airc.damping or 0, airc.damping_no_dampers or 0,
  table.concat(cfg.classes, ", "), cfg.speeds[1], cfg.speeds[#cfg.speeds],
  100 * sum.dlc / sum.n, 100 * sum.best, 100 * sum.worst, 100 * sum.nu / sum.n))
print(fmt("(%.1f s; results in %s/)", scenario.now() - wall0, cfg.dir))
