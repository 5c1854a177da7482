-- bench/mpi_sweep.lua — a 400-run sweep (the paper's truck, 4 multipliers x
-- 2 classes x 5 speeds x 10 seeds of 300 m) timed on rank 0; bench.lua runs
-- it under mpirun with 1, 2 and 4 ranks
local t0 = vrsh.clock()
local rows = sweep.run { multipliers = { KT = { 0.8, 1, 1.2, 1.4 } }, classes = { "C", "D" }, speeds = { 40, 55, 70, 85, 100 },
                         seeds = 10, road = { length = 300 }, progress = false }
local w = vrsh.clock() - t0
if vrsh.rank() == 0 then print(string.format("%d %.4f %.17g", #rows * 10, w, rows[7].dlc)) end
