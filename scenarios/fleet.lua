-- fleet.lua — where on the road the damage lands (fleet.run, vrsh-model(7),
-- FLEETS): 200 passes of the paper's truck at 72 +- 5 km/h over 1 km of ISO
-- level C; a mixed fleet of the library's vehicles at 60-90 km/h; and the
-- paper's truck made air-suspended (friction removed, as in
-- scenarios/roadfriendly.lua).  For each: the fleet's nu, the damage
-- concentration (p95 and max of the weighted aggregate force W against its
-- mean) and the spatial repeatability of the passes.
-- usage: vrsh scenarios/fleet.lua [DIR] [--quick] [--passes=N] [--length=M] [--workers=N]
-- writes DIR/fleet.txt/.csv/.json, fleet_W_<case>.png/.svg,
-- fleet_repeatability_<case>.png and fleet_<case>_bins.csv; DIR defaults to results/fleet
local scenario = require "vrsh.scenario"
local plot = require "vrsh.plot"
local fmt = string.format

local full = { passes = 200, length = 1000 }
local quick = { passes = 20, length = 200 }

local cfg = scenario.options("fleet", arg, {
  full = full, quick = quick, quick_help = "a short form (20 passes, 200 m) for tests",
  numbers = { { "passes", integer = true, min = 2, help = "passes per fleet" }, scenario.length("road length in m") } })
local wall0 = scenario.now()

local r = road.iso8608 { class = "C", length = cfg.length, seed = 1 }
local d = truck.new():describe()
d.name = "quynh2011-air"
for _, l in ipairs(d.links) do l.mu = nil end
local air = truck.build(d)
local mix = {}
for _, v in ipairs(truck.library()) do
  if v.name ~= "quarter" then mix[#mix + 1] = { truck = truck.new(v.name), share = 1 } end
end

local cases = {
  { name = "paper", label = "paper's truck, 72 +- 5 km/h", opts = { vehicles = { truck.new() }, speed = { mean = 72, sd = 5 } } },
  { name = "mixed", label = "library mix, 60-90 km/h", opts = { mix = mix, speed = { 60, 65, 70, 75, 80, 85, 90 } } },
  { name = "air", label = "paper's truck, no friction, 72 +- 5 km/h", opts = { vehicles = { air }, speed = { mean = 72, sd = 5 } } },
}
local rows = {}
for _, c in ipairs(cases) do
  local o = { road = r, passes = cfg.passes, seed = 1, workers = cfg.workers, label = "fleet " .. c.name }
  for k, v in pairs(c.opts) do o[k] = v end
  local t0 = scenario.now()
  local f = fleet.run(o)
  c.result = f
  local rep = f.repeatability
  rows[#rows + 1] = { case = c.label, passes = f.npasses, nu = f.nu,
    p95_mean = 0.5 * (f.left.concentration + f.right.concentration),
    max_mean = 0.5 * (f.left.weighted_max / f.left.nu + f.right.weighted_max / f.right.nu),
    repeatability = rep.mean, pairs = rep.pairs, seconds = scenario.now() - t0 }
  f:csv(cfg.dir .. "/fleet_" .. c.name .. "_bins.csv")
  for _, ext in ipairs(cfg.formats) do
    plot.fleet { f, file = fmt("%s/fleet_W_%s.%s", cfg.dir, c.name, ext), size = { 1000, 500 },
      title = fmt("W(x): %s, %d passes over %g m of level C", c.label, f.npasses, cfg.length) }
  end
  plot.fleet { f, what = "repeatability", file = fmt("%s/fleet_repeatability_%s.png", cfg.dir, c.name), size = { 600, 560 },
    title = fmt("repeatability: %s", c.label) }
end
rows.columns = { "case", "passes", "nu", "p95_mean", "max_mean", "repeatability", "pairs", "seconds" }
scenario.save(cfg, "fleet", rows, rows.columns, fmt("Where the damage lands: %d passes over %g m of ISO level C; nu = mean "
  .. "of W; p95_mean and max_mean = the 95th percentile and maximum of W over its mean (both tracks); repeatability = "
  .. "mean correlation of the first passes' forces along the road", cfg.passes, cfg.length))
local p, m, a = rows[1], rows[2], rows[3]
print(fmt("Conclusion: the paper's truck concentrates its damage: the worst 5 %% of the road takes %.2fx the mean "
  .. "fourth-power load (repeatability %.2f); a mixed fleet spreads it (%.2fx, repeatability %.2f); without friction "
  .. "the paper's truck gives nu %.3f against %.3f.", p.p95_mean, p.repeatability, m.p95_mean, m.repeatability, a.nu, p.nu))
print(fmt("(%.1f s; results in %s/)", scenario.now() - wall0, cfg.dir))
