-- kdmin_length.lua — kdmin is an extreme value: the minimum wheel force of a
-- record falls as the record grows.  Long runs (levels C and D at the class's
-- geometric mean and lower bound, 72 km/h) are cut into windows of 5 m .. 4 km
-- (their minima gathered during the run, simulate option 'minima') and the
-- window minima averaged; separate runs on roads of
-- 250 m .. 2 km (plus the warm-up) check them; 1 - 1.9*DLC (what the paper's
-- kdmin values fit, vrsh-model(7), THE PAPER'S RESULTS) is drawn beside.
-- usage: vrsh scenarios/kdmin_length.lua [DIR] [--quick]
-- writes kdmin_length.txt/.csv/.json, kdmin_length.png/.svg and one picture per
-- level (kdmin_length_C.png, ..._C_lower.png, ...)
local paper = require "vrsh.paper"
local figures = require("vrsh.scenario").load "figures.lua"
local cfg = paper.cli(arg, "kdmin_length")
local rows = figures.kdmin_length(cfg)
paper.wait()
print("results in " .. cfg.dir)
return rows
