-- fig8.lua — the paper's Fig. 8: the load-stress factor nu against the tyre
-- stiffness multiplier (KT1..KT5 x 0.5 .. 2.5) and the suspension stiffness
-- multiplier (K1..K3), level B at 72 km/h, with the multiplier at which nu
-- crosses 1.56 (linear interpolation); level C beside it for comparison.
-- usage: vrsh scenarios/fig8.lua [DIR] [--quick] [--seeds=N] [--length=M]
-- writes fig8.txt/.csv/.json, fig8_crossing.*, fig8_KT.png/.svg, fig8_K.png/.svg
local paper = require "vrsh.paper"
local figures = require("vrsh.scenario").load "figures.lua"
local cfg = paper.cli(arg, "fig8")
local rows, cross = figures.fig8(cfg)
paper.wait()
print("results in " .. cfg.dir)
return rows, cross
