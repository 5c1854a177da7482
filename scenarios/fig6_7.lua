-- fig6_7.lua — the paper's Figs. 6 and 7: kdmin, kdmax (Eq. 11) and the peak
-- form max F/F_S against speed (10-120 km/h) on levels A-E, seeds averaged;
-- levels C-E also with Gd(n0) at the lower bound of the class (vrsh-model(7), THE PAPER'S RESULTS).
-- usage: vrsh scenarios/fig6_7.lua [DIR] [--quick] [--seeds=N] [--length=M]
-- writes kd_speed.txt/.csv/.json, fig6_*.png/.svg, fig7_*.png/.svg
local paper = require "vrsh.paper"
local figures = require("vrsh.scenario").load "figures.lua"
local cfg = paper.cli(arg, "fig6_7")
local t0 = paper.now()
local rows = figures.kd_speed(cfg)
figures.fig6_7(cfg, rows)
paper.wait()
print(string.format("results in %s (%.1f s)", cfg.dir, paper.now() - t0))
return rows
