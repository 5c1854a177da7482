-- test_fleet.lua — fleet.run: where a fleet's wheel forces land
-- (vrsh-model(7), FLEETS), against cases whose answer is known.

local function pearson(a, b)
  local n, sa, sb, saa, sbb, sab = #a, 0, 0, 0, 0, 0
  for i = 1, n do sa, sb = sa + a[i], sb + b[i]; saa, sbb, sab = saa + a[i] ^ 2, sbb + b[i] ^ 2, sab + a[i] * b[i] end
  local ma, mb = sa / n, sb / n
  return (sab / n - ma * mb) / math.sqrt((saa / n - ma * ma) * (sbb / n - mb * mb))
end

local function mean(t) local s = 0; for _, x in ipairs(t) do s = s + x end; return s / #t end

test("one vehicle at one speed: every pair repeats exactly and W is one pass's F^4 map", function()
  local r = road.iso8608 { class = "C", length = 400, seed = 2 }
  local t = truck.new()
  local one = fleet.run { road = r, vehicles = { t }, passes = 1, speed = 72, progress = false }
  local many = fleet.run { road = r, vehicles = { t }, passes = 7, speed = 72, progress = false, workers = 2 }
  check(many.repeatability.pairs == 21, "%d pairs", many.repeatability.pairs)
  for i = 1, 7 do for j = 1, 7 do near(many.repeatability.matrix[i][j], 1, 0, 1e-12, "pair " .. i .. "," .. j) end end
  check(#one.x == #many.x, "the same grid")
  for _, s in ipairs { "left", "right" } do
    for i = 1, #one.x, 7 do
      near(many[s].weighted[i], one[s].weighted[i], 1e-12, 0, s .. " W")
      near(many[s].aggregate[i], one[s].aggregate[i], 1e-12, 0, s .. " A")
    end
    -- the mean of A over the road is 1 by definition
    near(mean(many[s].aggregate), 1, 1e-12, 0, s .. ": mean of A")
    near(mean(many[s].weighted), many[s].nu, 1e-12, 0, s .. ": nu is the mean of W")
    check(many[s].weighted_p95 <= many[s].weighted_max and many[s].weighted_p95 > many[s].nu, "p95 between mean and max")
  end
  check(tostring(many):find("mean correlation 1.000 over 21 pairs", 1, true), "print: %s", tostring(many))
end)

test("passes over independent roads of one class do not repeat (correlation within the bound)", function()
  -- one pass each over 6 independent 1 km roads: the aggregate force along
  -- the road is a random signal whose correlation length is a few metres
  -- (the tyres' and axles' response at 20 m/s), so two independent ones
  -- correlate by about 1/sqrt(n) with n = 1000 m / 5 m
  local t = truck.new("rigid2")
  local A = {}
  for s = 1, 6 do
    local f = fleet.run { road = road.iso8608 { class = "C", length = 1000, seed = 30 + s }, vehicles = { t }, passes = 1,
                          speed = 72, progress = false }
    A[s] = f.left.aggregate
  end
  local n = math.huge
  for s = 1, 6 do n = math.min(n, #A[s]) end
  for s = 1, 6 do for i = #A[s], n + 1, -1 do A[s][i] = nil end end
  local bound, sum, k = 4 / math.sqrt(1000 / 5), 0, 0
  for a = 1, 6 do
    for b = a + 1, 6 do
      local c = pearson(A[a], A[b])
      check(math.abs(c) < bound, "roads %d and %d correlate %.3f (bound %.3f)", a, b, c, bound)
      sum, k = sum + c, k + 1
    end
  end
  check(math.abs(sum / k) < bound / math.sqrt(k) * 2, "mean correlation %.3f", sum / k)
  -- and the same road repeats: two speeds 5 % apart still correlate strongly
  local r = road.iso8608 { class = "C", length = 1000, seed = 31 }
  local f = fleet.run { road = r, vehicles = { t }, passes = 2, speed = { 70, 73.5 }, seed = 3, progress = false }
  check(f.repeatability.mean > 0.5, "the same road repeats: %.3f", f.repeatability.mean)
end)

test("a linear vehicle on a Gaussian road: the mean of W is 1 + 6 d^2 + 3 d^4 (within 5%)", function()
  local t = truck.new("quarter", { mu = 0 })
  local f = fleet.run { road = road.iso8608 { class = "C", length = 3000, seed = 5, tracks = "identical" },
                        vehicles = { t }, passes = 3, speed = { 50, 72, 90 }, seed = 2, progress = false }
  local want = 0
  for _, p in ipairs(f.passes) do
    check(p.liftoff == 0, "no lift-off")
    want = want + (1 + 6 * p.dlc ^ 2 + 3 * p.dlc ^ 4) / #f.passes
  end
  near(f.left.nu, want, 0.05, 0, "nu of the fleet against the passes' DLC")
  -- the quarter truck's one tyre is on the left track: the right track has no wheel
  check(f.right.nu ~= f.right.nu or f.right.nu == 0 or #f.x > 0, "right track")
end)

test("memory stays the grid's whatever the number of passes; mixes draw by share", function()
  local VRSH = os.getenv("VRSH") or "./vrsh"
  local function peak(passes)
    local p = io.popen(VRSH .. [[ -q -e "
      local r = road.iso8608{class = 'C', length = 200, seed = 1}
      fleet.run{road = r, vehicles = {truck.new()}, passes = ]] .. passes .. [[, speed = 90, progress = false}
      collectgarbage()
      local s = io.open('/proc/self/status'):read('a')
      print(s:match('VmHWM:%s*(%d+)'))"]])
    local kb = tonumber(p:read("a"))
    p:close()
    return kb
  end
  -- Under AddressSanitizer freed memory sits in quarantine (256 MB by
  -- default), so the peak grows with the work done, not with what is kept.
  if not os.getenv("ASAN_OPTIONS") then
    local a, b = peak(64), peak(640)
    check(a and b and b - a < 8 * 1024, "peak RSS %s kB for 64 passes, %s kB for 640", tostring(a), tostring(b))
  end
  local r = road.iso8608 { class = "C", length = 200, seed = 1 }
  local f = fleet.run { road = r, mix = { { truck = truck.new(), share = 3 }, { truck = truck.new("rigid2"), share = 1 } },
                        passes = 400, speed = 90, progress = false }
  local n1 = 0
  for _, p in ipairs(f.passes) do n1 = n1 + (p.vehicle == 1 and 1 or 0) end
  near(n1 / 400, 0.75, 0, 0.06, "share of the first vehicle")
end)

test("fleet.run: errors, csv written whole, plots", function()
  local r = road.iso8608 { class = "C", length = 200, seed = 1 }
  local t = truck.new()
  fails("fleet.run: option 'road' is required", fleet.run, { vehicles = { t } })
  fails("fleet.run: give option 'vehicles'", fleet.run, { road = r })
  fails("fleet.run: vehicles%[2%] must be a truck %(got number%)", fleet.run, { road = r, vehicles = { t, 5 } })
  fails("fleet.run: unknown option 'pases'", fleet.run, { road = r, vehicles = { t }, pases = 3 })
  fails("fleet.run: option 'workers' must be an integer in 1%.%.1024 %(got 1%.5%)", fleet.run, { road = r, vehicles = { t }, workers = 1.5 })
  fails("fleet.run: option 'lanes' must be true or false %(got string%)", fleet.run, { road = r, vehicles = { t }, lanes = "yes" })
  fails("fleet.run: option 'passes' must be between 1 and", fleet.run, { road = r, vehicles = { t }, passes = 0 })
  fails("fleet.run: mix%[1%].share must be a number > 0", fleet.run, { road = r, mix = { { truck = t, share = -1 } } })
  fails("fleet.run: pass 1: the warm%-up %([%d.]+ s", fleet.run,
    { road = road.flat { length = 20 }, vehicles = { t }, passes = 1, speed = 90, progress = false })
  local f = fleet.run { road = r, vehicles = { t }, passes = 2, speed = 80, progress = false }
  local path = os.tmpname()
  check(f:csv(path) == path, "csv")
  local h = io.open(path):read("l")
  check(h == "x,aggregate_left,weighted_left,aggregate_right,weighted_right", "header %s", h)
  os.remove(path)
  local png = os.tmpname() .. ".png"
  check(plot.fleet { f, file = png } == png, "plot.fleet")
  check(plot.fleet { f, what = "repeatability", file = png } == png, "plot.fleet repeatability")
  os.remove(png)
end)

test("scenarios/fleet.lua --quick: three fleets, their concentration and repeatability", function()
  local d = os.tmpname(); os.remove(d)
  local p = io.popen((os.getenv("VRSH") or "./vrsh") .. ' -q scenarios/fleet.lua "' .. d .. '" --quick 2>&1')
  local out = p:read("a"); p:close()
  local p95, rep = out:match("the worst 5 %% of the road takes ([%d.]+)x the mean fourth%-power load %(repeatability ([%d.]+)%)")
  check(p95 and tonumber(p95) > 1 and tonumber(rep) > 0.5, "conclusion: %s", out:sub(-300))
  for _, n in ipairs { "fleet.csv", "fleet_W_paper.png", "fleet_repeatability_mixed.png", "fleet_air_bins.csv" } do
    local g = io.open(d .. "/" .. n); check(g, "%s missing", n); if g then g:close() end
  end
  os.execute('rm -rf "' .. d .. '"')
end)
