-- tests/mpi/cluster.lua — the same study in one process and on N ranks
-- (tests/test_mpi.sh compares the two outputs byte for byte): a sweep, a
-- safe-speed search and a fleet, every number printed with 17 digits.
local out = {}
local function put(fmt, ...) out[#out + 1] = string.format(fmt, ...) end
local rows = sweep.run { multipliers = { KT = { 0.8, 1.2 } }, classes = { "C", "D" }, speeds = { 50, 80 }, seeds = 2,
                         road = { length = 200 }, progress = false }
for _, r in ipairs(rows) do put("sweep %s %g %s %g %.17g %.17g %.17g", r.family, r.multiplier, r.class, r.speed, r.dlc, r.kdmax, r.nu) end
local v, info = sweep.safe_speed { class = "D", road = { length = 200 }, seeds = 2, scan = 20, progress = false }
put("safe %s", tostring(v))
local f = fleet.run { road = road.iso8608 { class = "C", length = 250, seed = 3 }, mix = { { truck = truck.new(), share = 1 },
  { truck = truck.new("rigid2"), share = 1 } }, passes = 10, speed = { mean = 72, sd = 5 }, progress = false }
put("fleet %.17g %.17g %.17g %.17g", f.nu, f.left.weighted_p95, f.right.weighted_max, f.repeatability.mean)
for i = 1, #f.x, 37 do put("W %d %.17g %.17g", i, f.left.weighted[i], f.right.aggregate[i]) end
-- a recorded job: its record arrives whole
local res = simulate_batch { { truck = truck.new("tractor6"), road = road.iso8608 { class = "C", length = 150, seed = 1 }, speed = 60 },
                             { truck = truck.new(), road = road.iso8608 { class = "D", length = 150, seed = 2 }, speed = 70 } }
for j, r in ipairs(res) do
  local s = r:series("F3L")
  put("record %d %d %.17g %.17g %.17g", j, #s, s[1], s[#s // 2], r.axles[2].dlc)
end
-- option 'minima' in a batch: every rank gets every job's minima (jobs of
-- other ranks through the exchange)
local mj = {}
for k = 1, 5 do
  mj[k] = { truck = truck.new(), road = road.iso8608 { class = "D", length = 150, seed = k }, speed = 50 + 5 * k,
            record = false, minima = { axles = { 2, 3 }, block = 97 } }
end
for j, r in ipairs(simulate_batch(mj, { progress = false })) do
  put("minima %d %.17g %d %.17g %.17g", j, r.minima.whole, #r.minima.blocks, r.minima.blocks[1], r.minima.blocks[#r.minima.blocks])
end
if vrsh.rank() == 0 then print(table.concat(out, "\n")) end
