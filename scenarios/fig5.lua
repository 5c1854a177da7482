-- fig5.lua — the paper's Fig. 5: wheel-force time histories of axles 1-4 on an
-- ISO 8608 level C road at 72 km/h (the statistics of the whole record too).
-- usage: vrsh scenarios/fig5.lua [DIR] [--quick]   (DIR default results/paper)
-- writes fig5.txt/.csv/.json, fig5_forces.csv (t_s, F1L_kN .. F4R_kN), fig5_axle1..4.png/.svg
local paper = require "vrsh.paper"
local figures = require("vrsh.scenario").load "figures.lua"
local cfg = paper.cli(arg, "fig5")
local out = figures.fig5(cfg)
paper.wait()
print("results in " .. cfg.dir)
return out
