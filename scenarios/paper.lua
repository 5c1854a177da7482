-- paper.lua — the whole reproduction of Le Van Quynh et al. (2011) in one run
-- (`make demo`): Fig. 5, Figs. 6-7, the safe-speed table, Fig. 8 and the
-- record-length study, then each headline number of vrsh-model(7), THE PAPER'S RESULTS, beside vrsh's
-- for Gd(n0) at the class's geometric mean and at its lower bound.
-- usage: vrsh scenarios/paper.lua [DIR] [--quick] [--seeds=N] [--length=M] [--workers=N]
-- Tables (txt, CSV, JSON) and plots (PNG, SVG) land in DIR (default results/paper).
local paper = require "vrsh.paper"
local figures = require("vrsh.scenario").load "figures.lua"
local report = require "vrsh.report"
local fmt = string.format
local cfg = paper.cli(arg, "paper")
local wall0, cpu0 = paper.now(), os.clock()
local times = {}
local function timed(name, f, ...)
  local w, c = paper.now(), os.clock()
  local r1, r2 = f(...)
  times[#times + 1] = { part = name, wall_s = paper.now() - w, cpu_s = os.clock() - c }
  return r1, r2
end

print(fmt("vrsh %s: the paper reproduction -> %s%s", vrsh.version or "", cfg.dir, cfg.quick and " (quick form)" or ""))
print(fmt("runs: %g m of road each (the record is that minus the warm-up), %d seeds, rk4 dt 1 ms\n",
  cfg.length, cfg.seeds))

timed("fig5", figures.fig5, cfg)
local grid = timed("fig6-7 grid", figures.kd_speed, cfg)
timed("fig6-7 tables and plots", figures.fig6_7, cfg, grid)
local safe = timed("safe speeds", figures.safe_speeds, cfg, grid, { "C", "D", "E" })
figures.save_safe(cfg, safe)
local _, cross = timed("fig8", figures.fig8, cfg)
local rec = timed("kdmin vs record length", figures.kdmin_length, cfg)
timed("the plots' end", paper.wait)   -- the plots are drawn in the background (scenario.plot)

local cmp = figures.compare(cfg, { grid = grid, safe = safe, cross = cross })
local wall, cpu = paper.now() - wall0, os.clock() - cpu0
local title = fmt("The paper (vrsh-model(7), THE PAPER'S RESULTS) beside vrsh: Gd0 at the class's geometric mean (vrsh's default) and at its\n"
  .. "lower bound; diff = vrsh - paper; closer = the Gd0 that is nearer the paper.")
local text = figures.compare_text(cmp, title)

-- what the record-length study says about kdmin
local notes = {}
for _, level in ipairs(cfg.rec.classes) do
  local rows = {}
  for _, r in ipairs(rec) do if r.class == level then rows[#rows + 1] = r end end
  local p = paper.paper["kdmin_" .. level:sub(1, 1) .. "72"]
  local x
  for i = 2, #rows do
    if p and rows[i - 1].kdmin23 >= p and rows[i].kdmin23 < p then
      -- log-linear interpolation of the record length where kdmin meets the paper's value
      local a, b = rows[i - 1], rows[i]
      local u = (p - a.kdmin23) / (b.kdmin23 - a.kdmin23)
      x = math.exp(math.log(a.length_m) + u * (math.log(b.length_m) - math.log(a.length_m)))
    end
  end
  if #rows > 0 then
    notes[#notes + 1] = fmt("  %-7s 72 km/h: kdmin (axles 2-3) %.3f for %g m records, %.3f for %g m; 1 - 1.9 DLC = %.3f;"
      .. "\n    the paper's %s is the mean minimum of a record of %s", level, rows[1].kdmin23, rows[1].length_m,
      rows[#rows].kdmin23, rows[#rows].length_m, rows[1].fit, p and fmt("%.2f", p) or "-",
      x and fmt("about %.0f m (%.2f s)", x, x / 20) or
        (p and rows[1].kdmin23 < p and fmt("less than %g m", rows[1].length_m) or "more than the longest"))
  end
end

local summary = table.concat({
  text, "",
  "kdmin is the minimum of the record, so it depends on the record length:",
  table.concat(notes, "\n"), "",
  figures.assumed_text(), "",
  fmt("Wall time %.1f s (CPU %.1f s on all threads, %d workers), by part:", wall, cpu, cfg.workers or paper.cores()),
}, "\n")
local tlines = {}
for _, t in ipairs(times) do tlines[#tlines + 1] = fmt("  %-26s %6.1f s  (CPU %5.1f s)", t.part, t.wall_s, t.cpu_s) end
summary = summary .. "\n" .. table.concat(tlines, "\n")
print(summary)
report.write(cfg.dir .. "/paper.txt", summary .. "\n")
report.csv(cmp, cfg.dir .. "/paper.csv", { "result", "paper", "mean", "d_mean", "lower", "d_lower", "closer" })
report.json({ comparison = cmp, wall_s = wall, cpu_s = cpu, parts = times, length_m = cfg.length, seeds = cfg.seeds,
  quick = cfg.quick, assumed = paper.assumed }, cfg.dir .. "/paper.json")
print(fmt("\n%d plot files (%s) and the tables (txt, CSV, JSON) are in %s/", #paper.plotted,
  table.concat(cfg.formats, ", "), cfg.dir))
return cmp
