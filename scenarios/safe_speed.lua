-- safe_speed.lua — the paper's safe-speed table: the highest speed at which
-- every axle keeps kdmin >= 0.5 and kdmax <= 1.5 on levels C, D and E, for
-- Gd(n0) at the class's geometric mean and at its lower bound, with kdmin as
-- the minimum of the record (vrsh-model(7), ASSESSMENT FACTORS) and as 1 - 1.9*DLC (vrsh-model(7), THE PAPER'S RESULTS).
-- The grid of speeds first (one batch), then bisection to 1 km/h below the
-- lowest grid speed that breaks the criterion, all searches stepped together.
-- usage: vrsh scenarios/safe_speed.lua [DIR] [--quick] [--seeds=N] [--length=M]
-- writes safe_speed.txt/.csv/.json
local paper = require "vrsh.paper"
local figures = require("vrsh.scenario").load "figures.lua"
local cfg = paper.cli(arg, "safe_speed")
local levels = { "C", "D", "E" }
local grid = figures.kd_speed(cfg, levels, levels)
local safe = figures.safe_speeds(cfg, grid, levels)
figures.save_safe(cfg, safe)
print("results in " .. cfg.dir)
return safe, grid
