-- test_truck.lua — truck.new, parameters as fields, validation, families,
-- static loads (vrsh-model(7), THE PAPER'S TRUCK, §4, §6), computed here independently.
local g = 9.81

test("defaults are vrsh-model(7), THE PAPER'S TRUCK", function()
  local t = truck.new()
  near(t.M1, 4871, 0); near(t.M2, 27542, 0); near(t.KT1, 8.9665e5, 0); near(t.KT3, 1.7933e6, 0)
  near(t.C2, 2.5539e4, 0); near(t.mu2, 0.06, 0); near(t.l9, 5.057, 0); near(t.vmu, 0.01, 0)
  near(t.Kbs3, 10 * t.K3, 1e-15); near(t.Kk, 1e7, 0); near(t.Icy, 2e4, 0); near(t.bk, 0.5, 0)
  near(t.l5, t.l9 - (t.l2 - t.l10), 1e-15); near(t.l5, 4.822, 0, 1e-12)
  local p, n = t:params(), 0
  for _ in pairs(p) do n = n + 1 end
  check(n == 57 and p.l5 == t.l5, "params(): %d names, l5 %s", n, tostring(p.l5))
  local info = truck.parameters()
  check(#info == 56, "truck.parameters(): %d", #info)
  check(p.l5 and truck.new { l5 = 4.822 }.l5 == p.l5, "l5 equal to the derived value is accepted")
  for _, q in ipairs(info) do
    near(p[q.name], q.value, 0, 0, q.name)
    check(type(q.unit) == "string" and #q.meaning > 3, "%s has no unit/meaning", q.name)
  end
end)

test("reading and writing parameters", function()
  local t = truck.new { KT2 = 2e6, mu1 = 0 }
  near(t.KT2, 2e6, 0); near(t.mu1, 0, 0); near(t.KT3, 1.7933e6, 0)
  t.KT2 = 2.5e6
  near(t.KT2, 2.5e6, 0)
  t.C1 = 0                                   -- damping may be 0
  near(t.C1, 0, 0)
  local u = truck.new(t:params())
  for k, v in pairs(t:params()) do near(u[k], v, 0, 0, k) end
  local c = t:copy()
  c.M1 = 5000
  near(t.M1, 4871, 0); near(c.M1, 5000, 0)
end)

test("unknown names list the closest", function()
  local t = truck.new()
  fails("unknown parameter or method 'KT6' %(did you mean KT1, KT2, KT3%?%)", function() return t.KT6 end)
  fails("truck: unknown parameter 'kt2' %(did you mean KT2", function() t.kt2 = 1 end)
  fails("truck.new: unknown parameter 'M3' %(did you mean M1, M2", truck.new, { M3 = 1 })
  fails("truck: 'l5' is derived %(l9 %- %(l2 %- l10%)%), not settable; change l2, l9 or l10 %(got 4; l9 %- %(l2 %- l10%) = 4.822%)",
    function() t.l5 = 4 end)
  fails("truck.new: 'l5' is derived", truck.new, { l9 = 6, l5 = 4.822 })
  t.l5 = t.l5                                  -- the derived value itself is harmless
  fails("'scale' is a method", function() t.scale = 1 end)
end)

test("bad values are refused and leave the truck unchanged", function()
  local t = truck.new()
  fails("truck: parameter 'M1' must be > 0 kg %(got %-1%)", function() t.M1 = -1 end)
  fails("parameter 'KT2' must be > 0 N/m %(got 0%)", function() t.KT2 = 0 end)
  fails("parameter 'C1' must be >= 0 N s/m %(got %-1%)", function() t.C1 = -1 end)
  fails("parameter 'mu2' must be a finite number %(got %-?nan%)", function() t.mu2 = 0 / 0 end)
  fails("parameter 'l1' must be a finite number %(got inf%)", function() t.l1 = math.huge end)
  fails("parameter 'K1' must be a number %(got string%)", function() t.K1 = "1e5" end)
  fails("truck.new: parameter 'Isx' must be > 0", truck.new, { Isx = -3 })
  -- the kingpin far behind the drive bogie: the front suspension would have to pull
  fails("truck: statically impossible parameters: static load S1 = %-[%d.e+]+ N is not > 0",
    function() t.l10 = 20 end)
  fails("truck.new: statically impossible", truck.new, { l10 = 20 })
  near(t.M1, 4871, 0); near(t.KT2, 1.7933e6, 0); near(t.C1, 1.277e4, 0); near(t.l10, 3.121, 0)
end)

test("static loads (§4) and axle distances (§6)", function()
  local t = truck.new()
  local s = t:static()
  local Ws, Wc = 27542 * g, 4871 * g
  local Pk = Ws * 4.862 / (5.057 + 4.862)
  local S2 = (Wc * 0.847 + Pk * (0.847 + 3.121)) / (0.847 + 3.356)
  local S1 = Wc + Pk - S2
  near(s.kingpin, Pk, 1e-12); near(s.suspension[1], S1, 1e-12); near(s.suspension[2], S2, 1e-12)
  near(s.suspension[3], Ws - Pk, 1e-12)
  local tonnes = { 5.23, 7.64, 7.64, 7.68, 7.68 }
  for a = 1, 5 do
    near(s.axles[a] / g / 1000, tonnes[a], 1e-3, 0, "axle " .. a)
    near(s.wheels[2 * a - 1], s.axles[a] / 2, 1e-15); near(s.wheels[2 * a], s.axles[a] / 2, 1e-15)
  end
  near(s.total, 35865 * g, 1e-12)
  near(s.wheels[1], (S1 + 584 * g) / 2, 1e-12)
  local d = t:distances()
  local want = { 0, 3.542, 4.864, 13.226, 14.548 }
  for a = 1, 5 do near(d[a], want[a], 0, 1e-9, "d" .. a) end
  -- the walking beam splits by lever arms
  local u = truck.new { l3 = 0.4, l4 = 0.8 }
  near(u:static().wheels[3] / u:static().wheels[5], 2, 1e-12)
  check(tostring(t):find("5.23 7.64 7.64 7.68 7.68 t"), "tostring: %s", tostring(t))
  check(tostring(u):find("2 changed: l3 l4"), "tostring: %s", tostring(u))
end)

test("family multipliers make a new truck", function()
  local t = truck.new()
  local u = t:scale { KT = 1.5, K = 2, m = 0.5, CT2 = 3 }
  for a = 1, 5 do near(u["KT" .. a], 1.5 * t["KT" .. a], 1e-15) end
  for k = 1, 3 do near(u["K" .. k], 2 * t["K" .. k], 1e-15); near(u["Kbs" .. k], t["Kbs" .. k], 0) end
  near(u.mA2, 0.5 * 1554, 1e-15); near(u.I3y, 300, 1e-15); near(u.M1, 4871, 0)
  near(u.CT2, 3 * t.CT2, 1e-15); near(u.CT3, t.CT3, 0)
  near(t.KT1, 8.9665e5, 0); near(t.K1, 1.131e5, 0)           -- original unchanged
  local v = t:scale { M = 2, mu = 0, fd = 0.5, C = 0 }
  near(v.Isy, 8e5, 1e-15); near(v.M2, 2 * 27542, 1e-15); near(v.mu3, 0, 0); near(v.fd1, 0.04, 1e-15)
  near(v.C2, 0, 0)
  fails("truck:scale: unknown family 'kt' %(did you mean KT", t.scale, t, { kt = 2 })
  fails("truck:scale: factor 'KT' must be a finite number >= 0 %(got %-1%)", t.scale, t, { KT = -1 })
  fails("truck:scale: parameter 'M1' must be > 0", t.scale, t, { M = 0 })
end)

test("metatable: name, completion list", function()
  local t = truck.new()
  local mt = getmetatable(t)
  check(rawget(mt, "__name") == "vrsh.truck", "__name %s", tostring(rawget(mt, "__name")))
  local names = {}
  for _, n in ipairs(rawget(mt, "__complete")) do names[n] = true end
  for _, n in ipairs { "KT2", "M1", "vmu", "l5", "params", "scale", "static", "distances", "copy" } do
    check(names[n], "__complete lacks %s", n)
  end
  fails("truck expected, got table", t.static, {})
end)

test("finite parameters whose static loads overflow are refused by name", function()
  fails("truck.new: statically impossible parameters: the static loads overflow %(weights inf N", truck.new, { M1 = 1e308 })
  local t = truck.new()
  fails("the static loads overflow", function() t.M2 = 1e308 end)
  near(t.M2, 27542, 0)   -- the truck is unchanged after the refused write
end)
