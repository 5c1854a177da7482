-- pending_vehicles_c.lua — the C vehicle engine (truck.build, t:describe,
-- t:static, simulate of a built truck) against tests/ref/vehicle.lua, the
-- independent pure-Lua implementation of VEHICLES.md.  Written against the
-- API contract before the C side exists; rename to tests/test_vehicles_c.lua
-- once truck.build lands (tests/run.sh runs tests/test_*.lua).  Until then
-- the tests that need truck.build fail with "truck.build not available".
--
-- Layouts: a 2-axle rigid truck, a tractor-semitrailer on an indeterminate
-- tridem, the paper's truck (truck.new():describe() and the reference's
-- paper()), and a 3-axle rigid truck with 0.3 m tyre footprints over steps.
-- Tolerances: statics 1e-9 relative; §8 factors 1e-6 relative (rk4, same
-- dt: the two implementations take the same steps), percentiles 2 bins
-- (0.002), lift-off and bump-stop shares exact (1e-12).
local here = (arg and arg[1] or "tests/pending_vehicles_c.lua"):match("^(.*)/[^/]*$") or "."
local V = dofile(here .. "/ref/vehicle.lua")
local ref = dofile(here .. "/ref/model.lua")
local cases = dofile(here .. "/ref/vehicle_cases.lua")

local function need_build()
  check(type(truck) == "table" and type(truck.build) == "function",
    "truck.build not available (truck.build = %s)", type(truck and truck.build))
end
local function need_api()
  check(type(simulate) == "function" and type(truck) == "table" and type(truck.new) == "function"
    and type(road) == "table" and type(road.profile) == "function", "simulate/truck.new/road.profile missing")
end

-- the layouts with their road and run options
local RUN = { speed = 60, warmup = 1.0005, duration = 4.0005, method = "rk4", dt = 1e-3, out_dt = 1e-3 }
local LAYOUTS = {
  { name = "rigid2", desc = cases.rigid2, road = cases.bumpy, opts = RUN },
  { name = "semi3 (tridem)", desc = cases.semi3, road = cases.bumpy, opts = RUN },
  { name = "paper (describe)", desc = function() return V.paper(ref.params()) end, road = cases.bumpy, opts = RUN },
  { name = "rigid3fp (footprint 0.3 m, steps)", desc = cases.rigid3fp, road = cases.steps,
    opts = { speed = 60, warmup = 1.0005, duration = 3.0005, method = "rk4", dt = 1e-3, out_dt = 1e-3 } },
}

local function c_road(roadf)
  local x, L, R = roadf()
  return road.profile { x = x, left = L, right = R }
end
local function ref_road(roadf)
  local _, L, R, dx = roadf()
  return V.road { dx = dx, left = L, right = R }
end

local function copy(t)
  local o = {}
  for k, v in pairs(t) do o[k] = v end
  return o
end

---------------------------------------------------------------------------
-- statics and descriptions
---------------------------------------------------------------------------

-- t:static() of the C side against the reference statics of veh
local function compare_static(st, veh, label, rtol)
  rtol = rtol or 1e-9
  local rs = veh.static
  local scale = rs.total
  check(type(st.tyres) == "table" and #st.tyres == #veh.tyres, "%s: static().tyres has %s entries, want %d",
    label, st.tyres and #st.tyres or "no", #veh.tyres)
  for i, t in ipairs(veh.tyres) do
    local c = st.tyres[i]
    check(c.name == t.name and c.axle == t.axle, "%s: static tyre %d is %s/%s, want %s/%d", label, i,
      tostring(c.name), tostring(c.axle), t.name, t.axle)
    near(c.force, rs.tyres[i].force, rtol, 0, label .. " tyre " .. t.name)
    near(st.wheels[i], rs.wheels[i], rtol, 0, label .. " wheels[" .. i .. "]")
  end
  check(type(st.links) == "table" and #st.links == #veh.links, "%s: static().links has %s entries, want %d",
    label, st.links and #st.links or "no", #veh.links)
  for e, l in ipairs(veh.links) do
    local c = st.links[e]
    check(c.name == l.name, "%s: static link %d is %s, want %s", label, e, tostring(c.name), l.name)
    near(c.force, rs.links[e].force, rtol, 1e-12 * scale, label .. " link " .. l.name)
  end
  check(#st.axles == #veh.axles, "%s: %d axles, want %d", label, #st.axles, #veh.axles)
  for a = 1, #veh.axles do near(st.axles[a], rs.axles[a], rtol, 0, label .. " axle " .. a) end
  near(st.total, rs.total, rtol, 0, label .. " total")
end

test("vehicles: truck.build(desc):static() = reference statics (1e-9) on every layout", function()
  need_build()
  for _, L in ipairs(LAYOUTS) do
    local desc = L.desc()
    compare_static(truck.build(desc):static(), V.build(desc), L.name)
  end
  local d = cases.semi3()
  d.bodies[1].x = 1.4                                     -- another load split
  compare_static(truck.build(d):static(), V.build(d), "semi3, CG moved")
end)

test("vehicles: truck.new():static() tyres/links = reference paper() statics; kingpin and S kept", function()
  need_api()
  local p = ref.params()
  local st = truck.new():static()
  compare_static(st, V.build(V.paper(p)), "truck.new()", 1e-12)
  local rs = ref.static(p)
  near(st.kingpin, rs.Pk, 1e-12, 0, "kingpin")
  for g = 1, 3 do near(st.suspension[g], rs.S[g], 1e-12, 0, "suspension " .. g) end
end)

-- resolved descriptions equal (V.describe of both through the reference)
local function compare_described(got, want, label, rtol)
  local a, b = V.describe(V.build(got)), V.describe(V.build(want))
  local function cmp(what, x, y)
    if type(y) == "number" then
      check(type(x) == "number" and math.abs(x - y) <= rtol * math.abs(y) + 1e-15,
        "%s: %s = %s, want %.17g", label, what, tostring(x), y)
    else
      check(x == y, "%s: %s = %s, want %s", label, what, tostring(x), tostring(y))
    end
  end
  cmp("g", a.g, b.g); cmp("vmu", a.vmu, b.vmu)
  for _, kind in ipairs { "bodies", "links", "tyres" } do
    check(#a[kind] == #b[kind], "%s: %d %s, want %d", label, #a[kind], kind, #b[kind])
    for i = 1, #b[kind] do
      local keys = {}
      for k in pairs(b[kind][i]) do keys[k] = true end
      for k in pairs(a[kind][i]) do keys[k] = true end
      for k in pairs(keys) do cmp(kind .. "[" .. i .. "]." .. k, a[kind][i][k], b[kind][i][k]) end
    end
  end
end

test("vehicles: t:describe() is plain resolved data and truck.build(t:describe()) == t", function()
  need_build()
  for _, L in ipairs(LAYOUTS) do
    local desc = L.desc()
    local t = truck.build(desc)
    local d = t:describe()
    check(type(d) == "table" and type(d.tyres) == "table", "%s: describe() gave %s", L.name, type(d))
    for i, ty in ipairs(d.tyres) do
      check(ty.track == "left" or ty.track == "right", "%s: tyres[%d].track = %s", L.name, i, tostring(ty.track))
      check(math.type(ty.axle) == "integer" or (type(ty.axle) == "number" and ty.axle % 1 == 0),
        "%s: tyres[%d].axle = %s", L.name, i, tostring(ty.axle))
    end
    -- numbers only (no expressions), and the same vehicle as the input
    local function numbers_only(tab, path)
      for k, v in pairs(tab) do
        if type(v) == "table" then numbers_only(v, path .. "." .. tostring(k))
        else
          check(type(v) == "number" or type(v) == "string", "%s: %s.%s is a %s", L.name, path, tostring(k), type(v))
          if type(v) == "string" then
            check(k == "name" or k == "upper" or k == "lower" or k == "body" or k == "track",
              "%s: %s.%s is the string '%s'", L.name, path, tostring(k), v)
          end
        end
      end
    end
    numbers_only(d, "describe()")
    compare_described(d, desc, L.name, 0)
    local st1, st2 = t:static(), truck.build(d):static()
    for i = 1, #st1.tyres do near(st2.tyres[i].force, st1.tyres[i].force, 1e-15, 0, L.name .. " round trip") end
  end
end)

test("vehicles: truck.new():describe() = the reference's paper() (vrsh-model(7), THE PAPER'S TRUCK)", function()
  need_build()
  local d = truck.new():describe()
  compare_described(d, V.paper(ref.params()), "truck.new():describe()", 1e-12)
  -- an altered truck too
  local over = { l3 = 0.55, l4 = 0.75, b2 = 0.9, bk = 0.4, l10 = 3.0, Kk = 5e6, M2 = 25000 }
  compare_described(truck.new(over):describe(), V.paper(ref.params(over)), "truck.new(over):describe()", 1e-12)
  local a, b = truck.build(d):static(), truck.new():static()
  for i = 1, 10 do near(a.tyres[i].force, b.wheels[i], 1e-12, 0, "built paper truck, tyre " .. i) end
end)

test("vehicles: truck.build errors name the element (contract wording where given)", function()
  need_build()
  local d = V.paper(ref.params())
  d.links[3].lower = "bogy2"
  local ok, err = pcall(truck.build, d)
  check(not ok and tostring(err):find("truck.build: links[3] ('2L'): lower body 'bogy2' not found (did you mean 'bogie2'?)",
    1, true), "paper truck with 'bogy2': %s", tostring(err))
  local bad = {}
  for _, c in ipairs(cases.bad()) do
    local okc, errc = pcall(truck.build, c.desc)
    errc = tostring(errc)
    if okc then bad[#bad + 1] = c.what .. ": no error"
    elseif not (errc:find("truck.build", 1, true) and errc:find(c.label, 1, true)) then
      bad[#bad + 1] = string.format("%s: '%s' does not contain '%s'", c.what, errc, c.label)
    end
  end
  check(#bad == 0, "%d error cases:\n  %s", #bad, table.concat(bad, "\n  "))
end)

---------------------------------------------------------------------------
-- runs
---------------------------------------------------------------------------
local FIELDS = { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "liftoff" }

-- every factor of a C result against the reference result; collects all differences
local function compare_factors(c, r, label, tol)
  tol = tol or { rel = 1e-6, abs = 1e-9, pct = 2e-3, share = 1e-12 }
  local bad = {}
  local function cmp(what, got, want, rtol, atol)
    if type(got) ~= "number" or not (math.abs(got - want) <= atol + rtol * math.abs(want)) then
      bad[#bad + 1] = string.format("%s = %s, reference %.10g", what, type(got) == "number"
        and string.format("%.10g (diff %.3g)", got, got - want) or tostring(got), want)
    end
  end
  local function group(what, cw, rw)
    for _, f in ipairs(FIELDS) do
      cmp(what .. " " .. f, cw[f], rw[f], tol.rel, f == "liftoff" and tol.share or tol.abs)
    end
    cmp(what .. " kd_p05", cw.kd_p05, rw.kd_p05, 0, tol.pct)
    cmp(what .. " kd_p95", cw.kd_p95, rw.kd_p95, 0, tol.pct)
  end
  check(#c.wheels == #r.wheels, "%s: %d wheels, want %d", label, #c.wheels, #r.wheels)
  for i, rw in ipairs(r.wheels) do
    local cw = c.wheels[i]
    check(cw.name == rw.name and cw.axle == rw.axle and cw.side == rw.side, "%s: wheel %d is %s/%s/%s, want %s/%d/%s",
      label, i, tostring(cw.name), tostring(cw.axle), tostring(cw.side), rw.name, rw.axle, rw.side)
    group("wheel " .. rw.name, cw, rw)
  end
  check(#c.axles == #r.axles, "%s: %d axles, want %d", label, #c.axles, #r.axles)
  for a, ra in ipairs(r.axles) do
    local ca = c.axles[a]
    check(ca.axle == a and ca.name == tostring(a), "%s: axles[%d] is %s/%s", label, a, tostring(ca.name), tostring(ca.axle))
    group("axle " .. a, ca, ra)
  end
  check(#c.suspension == #r.suspension, "%s: %d suspension entries, want %d", label, #c.suspension, #r.suspension)
  for k, rs in ipairs(r.suspension) do
    local cs = c.suspension[k]
    check(cs.name == rs.name, "%s: suspension[%d] is %s, want %s", label, k, tostring(cs.name), rs.name)
    cmp("suspension " .. rs.name .. " fd", cs.fd, rs.fd, 0, 0)
    cmp("suspension " .. rs.name .. " bumpstop", cs.bumpstop, rs.bumpstop, 0, tol.share)
    cmp("suspension " .. rs.name .. " max_compression", cs.max_compression, rs.max_compression, tol.rel,
      tol.abs * 0.1)
  end
  check(#bad == 0, "%s: %d differences:\n  %s", label, #bad, table.concat(bad, "\n  "))
end

-- the record: columns in the contract's order, series against the reference
local function compare_series(c, r, veh, label)
  local cols = c:columns()
  local want = r.record_columns
  check(#cols == #want, "%s: %d columns, want %d (%s)", label, #cols, #want, table.concat(want, " "))
  for i = 1, #want do check(cols[i] == want[i], "%s: column %d is %s, want %s", label, i, tostring(cols[i]), want[i]) end
  local ts = c:series("t")
  check(#ts == r.nsamples, "%s: %d samples, want %d", label, #ts, r.nsamples)
  for i = 1, #ts, 97 do near(ts[i], r.record.t[i], 1e-12, 0, label .. " t") end
  local Fmax = 0
  for _, t in ipairs(veh.tyres) do Fmax = math.max(Fmax, t.FS) end
  for i = 2, #want do
    local name = want[i]
    local s, w = c:series(name), r.record[name]
    -- forces (columns 2 .. 1 + #tyres) to 1e-8 of the largest static load: the
    -- same steps give the same histories to rounding (test_reference.lua
    -- measures 2.4e-9 N for the paper's truck); compressions and coordinates
    -- to 1e-9 m (rad)
    local atol = i <= 1 + #veh.tyres and 1e-8 * Fmax or 1e-9
    local worst, at = 0, 0
    for j = 1, #w do
      local e = math.abs(s[j] - w[j])
      if e > worst then worst, at = e, j end
    end
    check(worst <= atol, "%s: series %s differs by %g at t = %g", label, name, worst, r.record.t[at] or 0)
  end
end

local ref_cache = {}
local function ref_run(L)
  if not ref_cache[L.name] then
    local o = copy(L.opts)
    o.record = true
    ref_cache[L.name] = V.simulate(V.build(L.desc()), ref_road(L.road), o)
  end
  return ref_cache[L.name]
end

for _, L in ipairs(LAYOUTS) do
  test("vehicles: simulate(truck.build(" .. L.name .. ")) rk4 1 ms = reference (1e-6)", function()
    need_build()
    local r = ref_run(L)
    local anylift, anybs = false, false
    for _, w in ipairs(r.wheels) do anylift = anylift or w.liftoff > 0 end
    for _, s in ipairs(r.suspension) do anybs = anybs or s.bumpstop > 0 end
    check(anylift and anybs, "%s: the road reaches no lift-off (%s) or bump stop (%s)", L.name,
      tostring(anylift), tostring(anybs))
    local o = copy(L.opts)
    o.record = true
    local t = truck.build(L.desc())
    local c = simulate(t, c_road(L.road), o)
    compare_factors(c, r, L.name)
    compare_series(c, r, V.build(L.desc()), L.name)
  end)
end

test("vehicles: simulate(truck.new()) = reference paper() on the bumpy road (1e-6)", function()
  need_api()
  local L = LAYOUTS[3]
  local r = ref_run(L)
  compare_factors(simulate(truck.new(), c_road(L.road), copy(L.opts)), r, "truck.new()")
end)

test("vehicles: default warm-up (x_last − x0)/v + 2 s and default end (front tyre at the last sample)", function()
  need_build()
  local desc = cases.semi3()
  local veh = V.build(desc)
  local x, L, R, dx = cases.bumpy()
  local speed = 50
  local c = simulate(truck.build(desc), road.profile { x = x, left = L, right = R },
    { speed = speed, method = "rk4", dt = 1e-3 })
  local r = V.simulate(veh, V.road { dx = dx, left = L, right = R }, { speed = speed, dt = 1e-3 })
  check(veh.x0 == 1.2 and veh.xlast == 14.12 + 1.2, "semi3: x0 %g, x_last %g", veh.x0, veh.xlast)
  near(r.warmup, 14.12 / (speed / 3.6) + 2, 1e-14, 0, "reference warm-up")
  near(c.duration, (#x - 1) * dx / (speed / 3.6), 1e-9, 0, "res.duration")
  compare_factors(c, r, "semi3 defaults")
end)

test("vehicles: footprint 0.3 m changes the result the way the reference does (point vs footprint)", function()
  need_build()
  local o = copy(LAYOUTS[4].opts)
  local cp = simulate(truck.build(cases.rigid3fp(0)), c_road(cases.steps), o)
  local rp = V.simulate(cases.rigid3fp(0), ref_road(cases.steps), o)
  compare_factors(cp, rp, "rigid3fp, point contact")
  local rf = ref_run(LAYOUTS[4])
  check(math.abs(rf.wheels[1].kdmax_peak - rp.wheels[1].kdmax_peak) > 0.01, "the footprint makes no difference")
end)

test("vehicles: simulate(truck.build) with dt 0.5 ms, out_dt 2 ms on the tridem = reference", function()
  need_build()
  local o = { speed = 80, warmup = 0.9005, duration = 3.2005, method = "rk4", dt = 5e-4, out_dt = 2e-3 }
  local desc = cases.semi3()
  local c = simulate(truck.build(desc), c_road(cases.bumpy), o)
  local r = V.simulate(V.build(desc), ref_road(cases.bumpy), o)
  check(r.nsamples == 1150, "reference took %d samples", r.nsamples)   -- t = 0.902 .. 3.200
  compare_factors(c, r, "semi3 at 80 km/h, dt 0.5 ms")
end)
