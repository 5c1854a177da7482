-- paper.lua — the paper's own numbers (require "vrsh.paper"): the headline
-- results of Le Van Quynh et al. 2011 (vrsh-model(7), THE PAPER'S RESULTS),
-- its limits, the Gd(n0) of the ISO 8608 classes, the parameters vrsh
-- assumes, and the runs of the reproduction in its full and quick form with
-- their command line (paper.options).  The reproduction itself (the runs,
-- tables and figures) is scenarios/figures.lua; the command-line and output
-- helpers are vrsh.scenario's, which paper.* offers under the old names too.
local scenario = require "vrsh.scenario"

local M = {}

-- The paper's headline numbers (vrsh-model(7), THE PAPER'S RESULTS) ---------------------------------

M.paper = {
  kdmin_C72 = 0.55, kdmin_D72 = 0.22,       -- Fig. 6, axles 2 and 3
  kdmax_C72 = 1.39, kdmax_D72 = 1.68,       -- Fig. 7
  safe = { C = 70, D = 55, E = 30 },        -- km/h
  nu_KT = 1.93, nu_K = 2.2,                 -- Fig. 8: multiplier where nu crosses 1.56 (level B, 72 km/h)
}
M.limits = { kdmin = 0.5, kdmax = 1.5, nu = 1.56 }

-- Gd(n0) of each ISO 8608 class: the geometric mean (vrsh's default) and the
-- lower bound of the class (half of it), m^3
M.Gd0 = { A = 16e-6, B = 64e-6, C = 256e-6, D = 1024e-6, E = 4096e-6 }

-- the parameters vrsh-model(7), THE PAPER'S TRUCK marks as assumed (the paper does not print them)
M.assumed = { "b2", "b3", "Icy", "Icx", "Isy", "Isx", "I1x", "I2y", "I2x", "I3y", "I3x",
  "fd1", "fd2", "fd3", "Kbs1", "Kbs2", "Kbs3", "Kk", "Ck", "bk", "vmu" }

-- a class at its geometric mean ("mean") or lower bound ("lower") as
-- road.iso8608 options with a label ("C", "C lower")
function M.class_spec(level, bound)
  if bound == "lower" then
    return { class = level, Gd0 = M.Gd0[level] / 2, label = level .. " lower" }
  end
  return { class = level, label = level }
end

-- The runs of the reproduction and its command line ------------------------------

M.spec = {
  full = {
    length = 500, seeds = 4,
    speeds = { 10, 20, 30, 40, 50, 60, 70, 72, 80, 90, 100, 110, 120 },
    classes = { "A", "B", "C", "D", "E" }, lower = { "C", "D", "E" },
    fig5 = { class = "C", speed = 72, length = 500, seed = 1, t0 = 5, t1 = 10 },
    fig8 = { classes = { "B", "C" }, speed = 72, mult = { 0.5, 0.75, 1, 1.25, 1.5, 1.75, 2, 2.25, 2.5 } },
    rec = { classes = { "C", "D", "C lower", "D lower" }, speed = 72, length = 4000, seeds = 4,
            windows = { 5, 10, 25, 50, 100, 250, 500, 1000, 2000, 4000 }, roads = { 250, 2000 } },
  },
  quick = {
    length = 150, seeds = 2, speeds = { 30, 72 },
    classes = { "A", "B", "C", "D", "E" }, lower = { "C", "D", "E" },
    fig5 = { class = "C", speed = 72, length = 120, seed = 1, t0 = 3, t1 = 5 },
    fig8 = { classes = { "B" }, speed = 72, mult = { 0.5, 1, 2.5 } },
    rec = { classes = { "C" }, speed = 72, length = 400, seeds = 1, windows = { 25, 100, 300 }, roads = { 100, 300 } },   -- multiples of the first
  },
  dir = "results/paper",
  quick_help = "a short form (short roads, two speeds, few seeds) for tests",
  numbers = { scenario.seeds "seeds averaged per point", scenario.length() },
}

-- paper.options(argv [, name]) -> cfg of a paper scenario; raises on a bad
-- command line (scenario.parse with paper.spec)
function M.options(argv, name)
  return scenario.parse(name or "paper", argv, M.spec)
end

-- paper.cli(argv, name [, parse]) -> cfg: parse (default paper.options) of a
-- scenario's command line; a usage error prints the message and the usage
-- on stderr and exits with status 2
function M.cli(argv, name, parse)
  return scenario.cli(argv, name, parse or M.options)
end

-- the helpers every scenario shares, under the names they had here
for _, k in ipairs { "number_option", "mkdir", "cores", "now", "save", "plot", "wait", "plotted", "curves" } do
  M[k] = scenario[k]
end

return M
