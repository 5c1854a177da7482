-- test_vehicles.lua — trucks of any layout through the Lua API: describe /
-- build round trips bit for bit, the paper's truck through the general
-- engine, results shaped by the vehicle (wheels, axles, suspension, record
-- columns), truck kinds (paper, library, built) and their parameters, and
-- that a result or a batch keeps the vehicle it ran even when the truck is
-- changed afterwards.

local FACTORS = { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" }

-- every factor of a and b equal (==), wheels, axles and suspension
local function same(a, b, label)
  check(#a.wheels == #b.wheels and #a.axles == #b.axles and #a.suspension == #b.suspension, "%s: shapes", label)
  for _, part in ipairs { "wheels", "axles" } do
    for i, x in ipairs(a[part]) do
      for _, f in ipairs(FACTORS) do
        check(x[f] == b[part][i][f], "%s: %s[%d].%s %.17g vs %.17g", label, part, i, f, x[f], b[part][i][f])
      end
    end
  end
  for k, s in ipairs(a.suspension) do
    check(s.bumpstop == b.suspension[k].bumpstop and s.max_compression == b.suspension[k].max_compression,
      "%s: suspension[%d]", label, k)
  end
end

local BUMPY = road.iso8608 { class = "E", length = 160, seed = 3 }

test("truck.build(t:describe()) gives the same results bit for bit, for every kind of truck", function()
  local trucks = { truck.new(), truck.new { KT2 = 2.5e6, l3 = 0.5, fd2 = 0.02 } }
  for _, v in ipairs(truck.library()) do trucks[#trucks + 1] = truck.new(v.name) end
  for _, t in ipairs(trucks) do
    local b = truck.build(t:describe())
    local ra = simulate(t, BUMPY, { speed = 60 })
    local rb = simulate(b, BUMPY, { speed = 60 })
    same(ra, rb, tostring(t))
    local sa, sb = ra:series("F" .. ra.wheels[#ra.wheels].name), rb:series("F" .. rb.wheels[#rb.wheels].name)
    for i = 1, #sa, 97 do check(sa[i] == sb[i], "%s: record sample %d", tostring(t), i) end
    -- and the description of the copy is the description
    local d1, d2 = t:describe(), b:describe()
    check(#d1.bodies == #d2.bodies and #d1.links == #d2.links and #d1.tyres == #d2.tyres, "describe of the copy")
  end
  -- the bumpy road really is rough: wheels leave it and stops close
  local r = simulate(truck.new(), BUMPY, { speed = 60 })
  check(r.wheels[3].liftoff > 0 and r.suspension[1].bumpstop > 0, "road too smooth for the test")
end)

test("the paper's truck as a description: 14 DOFs in the paper's order, its layout and names", function()
  local t = truck.new()
  local d = t:describe()
  check(d.name == "quynh2011" and #d.bodies == 5 and #d.links == 8 and #d.tyres == 10, "layout")
  local names = {}
  for i, b in ipairs(d.bodies) do names[i] = b.name end
  check(table.concat(names, " ") == "tractor trailer axle1 bogie2 bogie3", "bodies %s", table.concat(names, " "))
  check(d.bodies[3].Iy == nil and d.bodies[3].Ix == 350, "axle1 rolls only")
  check(d.links[7].name == "kL" and d.links[7].upper == "trailer" and d.links[7].lower == "tractor" and d.links[7].k == 1e7,
    "fifth wheel link")
  near(d.tyres[3].x, 0.847 + 3.356 - 0.661, 1e-15, 0, "tyre 2L at d2")
  local res = simulate(t, road.flat { length = 100 }, { speed = 36, duration = 3, warmup = 0 })
  local cols = res:columns()
  check(cols[1] == "t" and cols[2] == "F1L" and cols[11] == "F5R" and cols[12] == "D1L" and cols[17] == "D3R", "force columns")
  check(cols[18] == "tractor.z" and cols[19] == "tractor.theta" and cols[24] == "axle1.z" and cols[25] == "axle1.phi"
        and cols[31] == "bogie3.phi" and #cols == 31, "DOF columns %s", table.concat(cols, ","))
  -- the static forces of every link and tyre, beside the closed-form ones
  local s = t:static()
  check(#s.tyres == 10 and #s.links == 8 and #s.axles == 5 and #s.wheels == 10, "static shape")
  near(s.links[7].force + s.links[8].force, s.kingpin, 1e-12, 0, "kingpin = fifth-wheel links")
  near(s.links[1].force + s.links[2].force, s.suspension[1], 1e-12, 0, "S1 = front links")
  local tot = 0
  for _, y in ipairs(s.tyres) do tot = tot + y.force end
  near(tot, s.total, 1e-14, 0, "total")
  near(s.total, (4871 + 27542 + 584 + 1554 + 1314) * 9.81, 1e-12, 0, "total = weight")
end)

test("results are shaped by the vehicle: tractor6 has 12 wheels, 6 axles, 12 suspension links", function()
  local t = truck.new("tractor6")
  local res = simulate(t, road.iso8608 { class = "C", length = 200, seed = 1 }, { speed = 72 })
  check(#res.wheels == 12 and #res.axles == 6 and #res.suspension == 12, "%d %d %d", #res.wheels, #res.axles, #res.suspension)
  for i, w in ipairs(res.wheels) do
    check(w.axle == (i + 1) // 2 and w.side == (i % 2 == 1 and "L" or "R"), "wheel %d axle %s side %s", i, w.axle, w.side)
  end
  -- an axle's static load is the sum of its tyres'
  for a, ax in ipairs(res.axles) do near(ax.Fs, res.wheels[2 * a - 1].Fs + res.wheels[2 * a].Fs, 1e-15, 0, "axle Fs") end
  check(res.suspension[1].name == "1L" and res.suspension[12].name == "6R" and res.suspension[12].group == 6, "suspension names")
  -- the default warm-up: the rear-most tyre 2 s on the road
  local d = t:describe()
  local x0, x1 = math.huge, -math.huge
  for _, y in ipairs(d.tyres) do x0 = math.min(x0, y.x); x1 = math.max(x1, y.x) end
  near(res.warmup, (x1 - x0) / 20 + 2, 1e-12, 0, "warm-up")
  check(tostring(res):find("\n   6 ", 1, true), "print(res) lists axle 6")
  local dist = t:distances()
  check(#dist == 6 and dist[1] == 0, "distances")
end)

test("a result and a batch keep the vehicle they ran; changing the truck builds a new one", function()
  local t = truck.new("rigid2")
  local r = road.iso8608 { class = "D", length = 150, seed = 2 }
  local a = simulate(t, r, { speed = 50 })
  local jobs = { { truck = t, road = r, speed = 50 }, { truck = t, road = r, speed = 50 } }
  local first = true
  local out = simulate_batch(jobs, { workers = 2, progress = function()
    if first then t.K1 = 2 * t.K1; first = false end   -- changes the truck while the workers run
  end })
  same(a, out[1], "batch job 1 ran the truck as it was")
  same(a, out[2], "batch job 2 ran the truck as it was")
  local b = simulate(t, r, { speed = 50 })
  check(b.axles[1].dlc ~= a.axles[1].dlc, "the changed truck gives other results")
  check(a.truck.K1 ~= t.K1 or first, "the result's truck is a copy")
  -- the record of the old result is still readable after collections
  collectgarbage(); collectgarbage()
  check(#a:series("F1L") == a.recorded, "record survives")
end)

test("truck kinds: parameters, families and errors", function()
  local p, l = truck.new(), truck.new("rigid3")
  local b = truck.build(l:describe())
  -- library: named parameters
  check(l.K2 > 0 and l:params().K2 == l.K2, "library params")
  local l2 = l:scale { KT = 2 }
  near(l2.KT1, 2 * l.KT1, 1e-15, 0, "scale KT1")
  check(l.KT1 ~= l2.KT1 and tostring(l2):find("rigid3", 1, true), "scale returns a new truck")
  fails("truck: parameter 'K2' must be a number %(got string%)", function() l.K2 = "1e5" end)
  fails("truck: parameter 'M' must be > 0 kg %(got 0%)", function() l.M = 0 end)
  fails("truck.new: unknown parameter or method 'Q' of vehicle 'rigid3'", truck.new, "rigid3", { Q = 1 })
  fails("truck:scale: unknown family 'KY' of vehicle 'rigid3' %(did you mean 'K", l.scale, l, { KY = 2 })
  fails("truck.new: argument 2 must be a table of parameters %(got number%)", truck.new, "rigid3", 5)
  -- built: no named parameters, generic families
  check(next(b:params()) == nil, "a built truck has no parameters")
  fails("truck: a built vehicle has no named parameters %(tried to set 'K1'%)", function() b.K1 = 1 end)
  fails("truck: unknown field 'K1' %(a built vehicle has no named parameters", function() return b.K1 end)
  local b2 = b:scale { K = 2, M = 1.1 }
  near(b2:describe().links[1].k, 2 * b:describe().links[1].k, 1e-15, 0, "built K family")
  near(b2:describe().bodies[1].mass, 1.1 * b:describe().bodies[1].mass, 1e-15, 0, "built M family")
  fails("truck:scale: unknown family 'KZ' %(did you mean 'KT'%?%)", b.scale, b, { KZ = 2 })
  -- the paper's truck keeps its own names
  check(p.KT2 == 1.7933e6 and p:params().l5 > 0, "paper params")
  -- a copy shares nothing that a change could reach
  local c = l:copy()
  c.K2 = 3 * c.K2
  check(c.K2 ~= l.K2, "copy is independent")
  -- truck.library
  local lib = truck.library()
  check(#lib >= 6, "%d library vehicles", #lib)
  for _, v in ipairs(lib) do
    local t = truck.new(v.name)
    check(#t:static().axles == v.axles, "%s: axles %d", v.name, v.axles)
  end
end)

test("truck.build: the description's types are checked before the rules", function()
  local d = truck.new("rigid2"):describe()
  d.bodies[1].mass = "heavy"
  fails("truck.build: bodies%[1%] %('body'%): mass must be a number %(got string%)", truck.build, d)
  d = truck.new("rigid2"):describe(); d.tyres[2].track = "middle"
  fails("truck.build: tyres%[2%] %('1R'%): track must be \"left\" or \"right\" %(got middle%)", truck.build, d)
  d = truck.new("rigid2"):describe(); d.tyres[2].axle = 1.5
  fails("truck.build: tyres%[2%] %('1R'%): axle must be a whole number", truck.build, d)
  d = truck.new("rigid2"):describe(); d.links[1].spring = 1
  fails("truck.build: links%[1%] %('1L'%): unknown field 'spring'", truck.build, d)
  d = truck.new("rigid2"):describe(); d.wheels = {}
  fails("truck.build: description: unknown field 'wheels' %(fields: name g vmu bodies links tyres%)", truck.build, d)
  d = truck.new("rigid2"):describe(); d.bodies.extra = {}
  fails("truck.build: bodies must be a list", truck.build, d)
  d = truck.new("rigid2"):describe(); d.bodies[1].name = string.rep("x", 40)
  fails("truck.build: bodies%[1%].-: name must be a name of at most 31 characters", truck.build, d)
  fails("truck.build: the description must be a table %(got no value%)", truck.build)
  fails("truck.build: the description must be a table %(got number%)", truck.build, 5)
  d = truck.new("rigid2"):describe(); d.tyres[1].k = 0 / 0
  fails("truck.build: tyres%[1%] %('1L'%): k must be a finite number %(got nan%)", truck.build, d)
end)
