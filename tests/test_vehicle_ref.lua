-- test_vehicle_ref.lua — self-checks of tests/ref/vehicle.lua, the independent
-- pure-Lua implementation of the general vehicle model (VEHICLES.md).  Needs
-- no C vehicle support: the general reference is held against the 14-DOF
-- reference of MODEL.md (tests/ref/model.lua), against equilibrium and hand
-- calculations, and against itself (energy, symmetry, rest, footprint maths).
local here = (arg and arg[1] or "tests/test_vehicle_ref.lua"):match("^(.*)/[^/]*$") or "."
local V = dofile(here .. "/ref/vehicle.lua")
local ref = dofile(here .. "/ref/model.lua")
local cases = dofile(here .. "/ref/vehicle_cases.lua")

local FACTORS = { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" }

local function relerr(a, b)
  if a == b then return 0 end
  return math.abs(a - b) / math.max(math.abs(b), 1e-300)
end

---------------------------------------------------------------------------
-- 1. the paper's truck (vrsh-model(7), THE PAPER'S TRUCK) = MODEL.md's 14-DOF reference
---------------------------------------------------------------------------

test("vref: paper() has MODEL.md's 14 DOFs in order, 10 tyres on 5 axles, 8 links", function()
  local veh = V.build(V.paper(ref.params()))
  local want = { "tractor.z", "tractor.theta", "tractor.phi", "trailer.z", "trailer.theta", "trailer.phi",
                 "axle1.z", "axle1.phi", "bogie2.z", "bogie2.theta", "bogie2.phi",
                 "bogie3.z", "bogie3.theta", "bogie3.phi" }
  check(veh.ndof == 14, "%d DOFs", veh.ndof)
  for i = 1, 14 do check(veh.dofs[i].name == want[i], "DOF %d is %s", i, veh.dofs[i].name) end
  check(#veh.tyres == 10 and #veh.links == 8 and #veh.axles == 5, "%d tyres, %d links, %d axles",
    #veh.tyres, #veh.links, #veh.axles)
  for w = 1, 10 do
    local t = veh.tyres[w]
    check(t.name == ref.WHEEL_NAMES[w] and t.axle == (w + 1) // 2 and t.track == (w % 2 == 1 and "left" or "right"),
      "tyre %d: %s axle %d %s", w, t.name, t.axle, t.track)
  end
  local d = ref.distances(ref.params())
  for w = 1, 10 do near(veh.tyres[w].x - veh.x0, d[(w + 1) // 2], 1e-14, 1e-15, "tyre x " .. w) end
  local names = { "1L", "1R", "2L", "2R", "3L", "3R", "kL", "kR" }
  for e = 1, 8 do check(veh.links[e].name == names[e], "link %d is %s", e, veh.links[e].name) end
  -- the description round-trips through describe()
  local again = V.build(V.describe(veh))
  for w = 1, 10 do near(again.static.wheels[w], veh.static.wheels[w], 0, 0, "round trip " .. w) end
end)

test("vref: paper() statics (K u = f) = vrsh-model(7), THE PAPER'S TRUCK closed form (1e-12), defaults and altered", function()
  for _, over in ipairs { {}, { l3 = 0.5, l4 = 0.8, l7 = 0.7, l8 = 0.6, M2 = 20000, l10 = 3.0, b2 = 0.9,
                                bk = 0.4, Kk = 3e6, KT3 = 2.5e6, K2 = 5e5 } } do
    local p = ref.params(over)
    local st, rs = V.build(V.paper(p)).static, ref.static(p)
    for w = 1, 10 do near(st.tyres[w].force, rs.wheels[w], 1e-12, 0, "tyre " .. w) end
    for a = 1, 5 do near(st.axles[a], rs.axles[a], 1e-12, 0, "axle " .. a) end
    local S = { rs.S[1] / 2, rs.S[1] / 2, rs.S[2] / 2, rs.S[2] / 2, rs.S[3] / 2, rs.S[3] / 2, rs.Pk / 2, rs.Pk / 2 }
    for e = 1, 8 do near(st.links[e].force, S[e], 1e-12, 0, "link " .. st.links[e].name) end
    near(st.total, rs.total, 1e-12, 0, "total")
  end
end)

-- compare every factor of two results (the wheel/axle/suspension tables)
local function compare(got, want, rtol, label)
  local worst, where = 0, ""
  local function cmp(what, a, b, atol)
    local e = math.abs(a - b) / (math.abs(b) + atol / rtol)
    if e > worst then worst, where = e, what end
    check(math.abs(a - b) <= rtol * math.abs(b) + atol, "%s %s: %.15g vs %.15g", label, what, a, b)
  end
  for w = 1, #want.wheels do
    for _, f in ipairs(FACTORS) do cmp("wheel " .. w .. " " .. f, got.wheels[w][f], want.wheels[w][f], 1e-15) end
  end
  for a = 1, #want.axles do
    for _, f in ipairs(FACTORS) do cmp("axle " .. a .. " " .. f, got.axles[a][f], want.axles[a][f], 1e-15) end
  end
  for k = 1, #want.suspension do
    cmp("susp " .. k .. " bumpstop", got.suspension[k].bumpstop, want.suspension[k].bumpstop, 1e-15)
    cmp("susp " .. k .. " max_compression", got.suspension[k].max_compression,
      want.suspension[k].max_compression, 1e-15)
  end
  return worst, where
end

test("vref: paper() on the bumpy road = tests/ref/model.lua (every factor to 1e-9, forces to 1e-6 N)", function()
  local x, L, R, dx = cases.bumpy()
  local o = { speed = 60, warmup = 1.0005, duration = 4, dt = 1e-3, out_dt = 1e-3, record = true }
  local p = ref.params()
  local want = ref.simulate(p, ref.road { dx = dx, left = L, right = R }, o)
  local got = V.simulate(V.build(V.paper(p)), V.road { dx = dx, left = L, right = R }, o)
  check(want.wheels[3].liftoff > 0 and want.suspension[1].bumpstop > 0, "road not violent enough")
  check(got.nsamples == want.nsamples, "%d samples vs %d", got.nsamples, want.nsamples)
  for w = 1, 10 do
    check(got.wheels[w].name == want.wheels[w].name and got.wheels[w].axle == want.wheels[w].axle
      and got.wheels[w].side == want.wheels[w].side, "wheel %d labels", w)
  end
  for k = 1, 6 do check(got.suspension[k].name == ref.SUSP_NAMES[k], "suspension %d", k) end
  compare(got, want, 1e-9, "default truck")
  local worst = 0
  for w = 1, 10 do
    local a, b = got.record["F" .. ref.WHEEL_NAMES[w]], want.record[w]
    for i = 1, #b do worst = math.max(worst, math.abs(a[i] - b[i])) end
  end
  check(worst < 1e-6, "force histories differ by %g N", worst)
  -- altered truck (every length different, families scaled), dt 0.5 ms, out_dt 2 ms
  local over = { l3 = 0.55, l4 = 0.75, l7 = 0.70, l8 = 0.62, b1 = 1.0, b2 = 0.9, b3 = 1.05, bk = 0.4,
                 l1 = 0.9, l10 = 3.0, Icy = 2.5e4, I2y = 650, Kk = 5e6, Ck = 3e4, fd2 = 0.05, CT3 = 3000 }
  p = ref.params(over, { KT = 1.5, K = 2, mu = 0.5, C = 0.8, M = 1.1, m = 0.9 })
  o = { speed = 90, warmup = 0.8005, duration = 3.2005, dt = 5e-4, out_dt = 2e-3 }
  want = ref.simulate(p, ref.road { dx = dx, left = L, right = R }, o)
  got = V.simulate(V.paper(p), V.road { dx = dx, left = L, right = R }, o)
  check(got.nsamples == 1200, "%d samples", got.nsamples)
  compare(got, want, 1e-9, "altered truck")
end)

test("vref: road spline = model.lua's spline; default warm-up and end as MODEL.md for the paper's truck", function()
  local x, L, R, dx = cases.bumpy()
  local a, b = V.road { x = x, left = L, right = R }, ref.road { x = x, left = L, right = R }
  for _, xx in ipairs { -1, 0, 0.013, 7.77, 30.5, 31.001, 79.99, 80.02, 100 } do
    for s = 1, 2 do
      local h1, s1 = a:eval(s, xx)
      local h2, s2 = b:eval(s, xx)
      near(h1, h2, 0, 1e-15, "h at " .. xx); near(s1, s2, 0, 1e-13, "slope at " .. xx)
    end
  end
  local p = ref.params()
  local r = V.simulate(V.paper(p), a, { speed = 60, dt = 1e-3 })
  near(r.warmup, ref.distances(p)[5] / (60 / 3.6) + 2, 1e-15, 0, "warm-up")
  near(r.duration, 80.02 / (60 / 3.6), 1e-15, 0, "duration")
end)

---------------------------------------------------------------------------
-- 2. statics of other layouts
---------------------------------------------------------------------------

-- a determinate layout: a deck (z, θ, φ) on three links, two onto a front
-- axle (z, φ) at y = +0.9 and −0.7, one onto a rear axle (z, φ) at y = 0.15;
-- each axle on two tyres at unequal |y|.  Nothing symmetric.
local function tripod(ks)
  ks = ks or {}
  local function k(name, v) return v * (ks[name] or 1) end
  return {
    bodies = {
      { name = "deck", mass = 9000, Iy = 3e4, Ix = 6e3, x = 2.0 },
      { name = "front", mass = 500, Ix = 300, x = 0 },
      { name = "rear", mass = 900, Ix = 500, x = 5.2 },
    },
    links = {
      { name = "a", upper = "deck", lower = "front", x = 0, y = 0.9, k = k("a", 3e5) },
      { name = "b", upper = "deck", lower = "front", x = 0, y = -0.7, k = k("b", 2e5) },
      { name = "c", upper = "deck", lower = "rear", x = 5.2, y = 0.15, k = k("c", 7e5) },
    },
    tyres = {
      { name = "fl", body = "front", x = 0, y = 1.0, k = k("fl", 8e5) },
      { name = "fr", body = "front", x = 0, y = -1.05, k = k("fr", 1.1e6) },
      { name = "rl", body = "rear", x = 5.2, y = 0.95, k = k("rl", 1.7e6) },
      { name = "rr", body = "rear", x = 5.2, y = -0.9, k = k("rr", 1.4e6) },
    },
  }
end

test("vref: statics of a determinate layout = equilibrium alone (any stiffnesses)", function()
  local g = 9.81
  local W = 9000 * g
  -- deck: Sa + Sb + Sc = W; pitch about its CG (x = 2): 2·(Sa + Sb) + (2 − 5.2)·Sc = 0;
  -- roll: 0.9·Sa − 0.7·Sb + 0.15·Sc = 0
  local Sc = W * 2 / 5.2
  local A = W * 3.2 / 5.2
  local Sa = (0.7 * A - 0.15 * Sc) / 1.6
  local Sb = A - Sa
  -- an axle on two tyres at yL > 0 > yR carrying P with roll moment Mx (about y = 0):
  -- FL = (Mx − P·yR)/(yL − yR), FR = P − FL
  local function pair(P, Mx, yL, yR)
    local FL = (Mx - P * yR) / (yL - yR)
    return FL, P - FL
  end
  local fl, fr = pair(A + 500 * g, 0.9 * Sa - 0.7 * Sb, 1.0, -1.05)
  local rl, rr = pair(Sc + 900 * g, 0.15 * Sc, 0.95, -0.9)
  for _, ks in ipairs { {}, { a = 3, fl = 0.4, rr = 2.5 }, { b = 0.2, c = 5, fr = 1.7, rl = 0.3 } } do
    local st = V.build(tripod(ks)).static
    near(st.links[1].force, Sa, 1e-12, 0, "Sa"); near(st.links[2].force, Sb, 1e-12, 0, "Sb")
    near(st.links[3].force, Sc, 1e-12, 0, "Sc")
    near(st.wheels[1], fl, 1e-12, 0, "fl"); near(st.wheels[2], fr, 1e-12, 0, "fr")
    near(st.wheels[3], rl, 1e-12, 0, "rl"); near(st.wheels[4], rr, 1e-12, 0, "rr")
    near(st.total, (9000 + 500 + 900) * g, 1e-13, 0, "total")
    near(st.axles[1], fl + fr, 1e-12, 0, "axle 1"); near(st.axles[2], rl + rr, 1e-12, 0, "axle 2")
  end
end)

-- an indeterminate tridem: a rigid body (z, θ; no roll) of mass M with its CG
-- at X on three independent axles i = 1, 2, 3 at x_i; axle i (bounce only,
-- mass m_i) hangs on one link (k_i, at y = 0) and stands on two tyres (kt_i
-- each, y = ±0.9).
local function tridem(M, X, xs, k, kt, m)
  local d = { bodies = { { name = "semi", mass = M, Iy = 3e5, x = X } }, links = {}, tyres = {} }
  for i = 1, 3 do
    local a = "a" .. i
    d.bodies[#d.bodies + 1] = { name = a, mass = m[i], x = xs[i] }
    d.links[i] = { name = a, upper = "semi", lower = a, x = xs[i], y = 0, k = k[i] }
    d.tyres[#d.tyres + 1] = { name = a .. "L", body = a, x = xs[i], y = 0.9, k = kt[i] }
    d.tyres[#d.tyres + 1] = { name = a .. "R", body = a, x = xs[i], y = -0.9, k = kt[i] }
  end
  return d
end

test("vref: statics of an indeterminate tridem = hand calculation", function()
  --[[ Hand calculation.  u: static deflection (z, θ of the body; a_i of axle i).
       Body point above axle i moves by w_i = z + d_i·θ with d_i = X − x_i.
       Axle i: its two tyres carry S_i + m_i·g:  −2·kt_i·a_i = S_i + m_i·g.
       Link i: S_i = k_i·Δ_i = k_i·(a_i − w_i).
       Eliminating a_i:  S_i = −k*_i·(w_i + c_i),
            k*_i = 2·k_i·kt_i / (k_i + 2·kt_i)   (link and tyre pair in series),
            c_i  = m_i·g / (2·kt_i)              (the axle's own sag).
       Body equilibrium:  Σ S_i = M·g,  Σ d_i·S_i = 0, i.e. with
            A = Σk*, B = Σk*·d, C = Σk*·d², P = Σk*·c, Q = Σk*·d·c:
            A·z + B·θ = −M·g − P,   B·z + C·θ = −Q
            z = ((−M·g − P)·C + Q·B)/(A·C − B²),  θ = (−Q·A + (M·g + P)·B)/(A·C − B²).
       Tyres: F = (S_i + m_i·g)/2 each.
       Special case, identical axles at x_m − s, x_m, x_m + s and the CG a
       distance e behind the middle one (d = e + s, e, e − s): c_i and k*_i
       drop out and the loads are linear in x, as for a rigid beam on equal
       springs:  S_front = M·g·(1/3 − e/(2s)),  S_mid = M·g/3,
                 S_rear = M·g·(1/3 + e/(2s)).
       With M = 20000 kg, s = 1.31 m, e = 0.4 m:  S = 196200·(1/3 ∓ 0.152672):
       front 35445.8 N, middle 65400 N, rear 95354.2 N.                      ]]
  local g = 9.81
  local M, s, e, xm = 20000, 1.31, 0.4, 10
  local st = V.build(tridem(M, xm + e, { xm - s, xm, xm + s }, { 5e5, 5e5, 5e5 }, { 1.6e6, 1.6e6, 1.6e6 },
    { 700, 700, 700 })).static
  local W = M * g
  local S = { W * (1 / 3 - e / (2 * s)), W / 3, W * (1 / 3 + e / (2 * s)) }
  near(S[1], 35445.8, 0, 0.05, "hand value front"); near(S[3], 95354.2, 0, 0.05, "hand value rear")
  for i = 1, 3 do
    near(st.links[i].force, S[i], 1e-12, 0, "S" .. i)
    near(st.wheels[2 * i - 1], (S[i] + 700 * g) / 2, 1e-12, 0, "tyre L " .. i)
    near(st.wheels[2 * i], (S[i] + 700 * g) / 2, 1e-12, 0, "tyre R " .. i)
    near(st.axles[i], S[i] + 700 * g, 1e-12, 0, "axle " .. i)
  end
  -- the general case: unequal spacing, stiffnesses and masses
  local xs, k, kt, m, X = { 11.2, 12.4, 13.9 }, { 4e5, 6.5e5, 3e5 }, { 1.5e6, 1.9e6, 1.2e6 }, { 650, 800, 720 }, 12.9
  st = V.build(tridem(M, X, xs, k, kt, m)).static
  local A, B, Cc, P, Q = 0, 0, 0, 0, 0
  local ks, c, d = {}, {}, {}
  for i = 1, 3 do
    ks[i] = 2 * k[i] * kt[i] / (k[i] + 2 * kt[i])
    c[i] = m[i] * g / (2 * kt[i])
    d[i] = X - xs[i]
    A, B, Cc = A + ks[i], B + ks[i] * d[i], Cc + ks[i] * d[i] ^ 2
    P, Q = P + ks[i] * c[i], Q + ks[i] * d[i] * c[i]
  end
  local det = A * Cc - B * B
  local z = ((-M * g - P) * Cc + Q * B) / det
  local th = (-Q * A + (M * g + P) * B) / det
  local sum = 0
  for i = 1, 3 do
    local Si = -ks[i] * (z + d[i] * th + c[i])
    sum = sum + Si
    near(st.links[i].force, Si, 1e-11, 0, "general S" .. i)
    near(st.wheels[2 * i - 1], (Si + m[i] * g) / 2, 1e-11, 0, "general tyre " .. i)
  end
  near(sum, M * g, 1e-12, 0, "sum of the hand-calculated link forces")
  -- the deflections themselves
  near(st.u[1], z, 1e-11, 0, "body z"); near(st.u[2], th, 1e-10, 1e-15, "body θ")
end)

test("vref: axle numbering (1 mm rule from the front-most tyre of each axle), tracks, explicit axle", function()
  local d = { bodies = { { name = "b", mass = 5000, Iy = 1e4, Ix = 2e3, x = 2 } }, tyres = {} }
  -- x and an explicit axle, listed out of order
  local T = {
    { 3.0008 }, { 0 }, { 1.0011 }, { 3.0 }, { 0.0009 }, { 1.0 }, { 3.0016 }, { 1.0011, 5 }, { 3.0 }, { 0.0009 },
  }
  -- sorted: 0 0.0009 0.0009 | 1.0 | 1.0011 1.0011 | 3.0 3.0 3.0008 | 3.0016
  local want = { 4, 1, 3, 4, 1, 2, 5, 5, 4, 1 }
  for i, t in ipairs(T) do
    d.tyres[i] = { body = "b", x = t[1], y = (i % 2 == 1) and 1 or -1, k = 1e6, axle = t[2] }
  end
  local veh = V.build(d)
  for i = 1, #T do
    check(veh.tyres[i].axle == want[i], "tyre %d at x = %g: axle %d, want %d", i, T[i][1], veh.tyres[i].axle, want[i])
    check(veh.tyres[i].name == tostring(i), "default name %s", veh.tyres[i].name)
    check(veh.tyres[i].track == ((i % 2 == 1) and "left" or "right"), "track by the sign of y")
  end
  check(veh.x0 == 0 and veh.xlast == 3.0016, "x0 %g, x_last %g", veh.x0, veh.xlast)
  -- y = 0 needs a track; then it is used
  d.tyres[1].y, d.tyres[1].track = 0, "right"
  check(V.build(d).tyres[1].track == "right", "explicit track")
  -- an explicit number that leaves an axle without tyres
  d.tyres[7].axle = 9
  fails("axle 6 has no tyre", V.build, d)
end)

test("vref: invalid descriptions raise errors naming the element (vrsh-model(7), THE DESCRIPTION, §4)", function()
  for _, c in ipairs(cases.bad()) do
    local ok, err = pcall(V.build, c.desc)
    check(not ok, "%s: no error", c.what)
    check(err:find("truck.build: ", 1, true) == 1 and err:find(c.where, 1, true),
      "%s: error '%s' does not name '%s'", c.what, err, c.where)
  end
  -- the contract's example, verbatim
  local d = V.paper(ref.params())
  d.links[3].lower = "bogy2"
  local ok, err = pcall(V.build, d)
  check(not ok and err == "truck.build: links[3] ('2L'): lower body 'bogy2' not found (did you mean 'bogie2'?)",
    "%s", tostring(err))
  -- and the good ones build
  for _, f in ipairs { cases.rigid2, cases.semi3, cases.rigid3fp } do V.build(f()) end
end)

---------------------------------------------------------------------------
-- 3. dynamics against itself
---------------------------------------------------------------------------

test("vref: at rest on a flat road the state stays exactly 0 (semitrailer on a tridem, footprints)", function()
  local d = cases.semi3()
  for _, t in ipairs(d.tyres) do t.footprint = 0.25 end
  local flat = V.road { dx = 0.5, left = { 0, 0, 0, 0 } }
  local ymax = 0
  local res = V.simulate(d, flat, { speed = 50, warmup = 0, duration = 3, observe = function(_, y)
    for i = 1, #y do ymax = math.max(ymax, math.abs(y[i])) end
  end })
  check(ymax == 0, "max |y| = %g", ymax)
  for w = 1, #res.wheels do
    near(res.wheels[w].dlc, 0, 0, 1e-15, "dlc"); near(res.wheels[w].kdmin, 1, 1e-14, 0, "kdmin")
  end
end)

test("vref: undamped frictionless energy is conserved through lift-off and bump-stop contact", function()
  local d = cases.semi3()
  for _, l in ipairs(d.links) do l.c, l.mu, l.friction, l.vmu = 0, nil, nil, nil end
  for _, t in ipairs(d.tyres) do t.c = 0 end
  local veh = V.build(d)
  local st = veh.static
  local flat = V.road { dx = 1, left = { 0, 0 } }
  local y0 = {}
  for i = 1, 2 * veh.ndof do y0[i] = 0 end
  local idx = {}
  for i, dof in ipairs(veh.dofs) do idx[dof.name] = i end
  local n = veh.ndof
  -- raised by 5 cm (above the static tyre compressions), pitched, rolled, pushed down
  for _, b in ipairs(veh.bodies) do y0[idx[b.name .. ".z"]] = 0.05 end
  y0[idx["tractor.phi"]], y0[idx["trailer.theta"]], y0[idx["t1.phi"]] = 0.02, 0.006, 0.03
  y0[n + idx["tractor.z"]], y0[n + idx["trailer.z"]], y0[n + idx["steer.phi"]] = -1.0, -0.9, 0.5
  local drift = {}
  for _, dt in ipairs { 1e-3, 2.5e-4 } do
    local E0, emax, nlift, nbs, tmp = nil, 0, 0, 0, {}
    local function energy(t, y, inst)
      inst.rhs(t, y, tmp)
      local E = 0
      for i = 1, n do E = E + 0.5 * veh.dofs[i].inertia * y[n + i] ^ 2 end
      for e, l in ipairs(veh.links) do
        local D = inst.D[e]
        E = E + 0.5 * l.k * D * D
        if l.fd and D > l.fd then E = E + 0.5 * l.kbs * (D - l.fd) ^ 2; if l.kbs > 0 then nbs = nbs + 1 end end
      end
      for _, t in ipairs(veh.tyres) do
        local xi = V.dot(t.J, y)
        local del = t.FS / t.k - xi
        if del > 0 then E = E + 0.5 * t.k * del * del else nlift = nlift + 1 end
        E = E + t.FS * xi
      end
      E0 = E0 or E
      emax = math.max(emax, math.abs(E - E0))
    end
    V.simulate(veh, flat, { speed = 36, warmup = 0, duration = 3, dt = dt, out_dt = dt, y0 = y0, observe = energy })
    check(nlift > 0.05 * 3 / dt and nbs > 0.01 * 3 / dt, "no lift-off (%d) or bump stop (%d)", nlift, nbs)
    drift[#drift + 1] = emax / E0
  end
  check(drift[1] < 1e-3 and drift[2] < 1.5e-4 and drift[2] < drift[1] / 4,
    "energy drift %.3g (dt 1 ms), %.3g (dt 0.25 ms)", drift[1], drift[2])
end)

test("vref: a mirrored vehicle on the mirrored road gives the same factors", function()
  local x, L, R, dx = cases.bumpy()
  local o = { speed = 60, warmup = 1.0005, duration = 3 }
  local d = cases.rigid2()
  local a = V.simulate(d, V.road { dx = dx, left = L, right = R }, o)
  for _, l in ipairs(d.links) do l.y = -l.y end
  for _, t in ipairs(d.tyres) do t.y = -t.y end
  local b = V.simulate(d, V.road { dx = dx, left = R, right = L }, o)
  for w = 1, 4 do
    check(a.wheels[w].side ~= b.wheels[w].side, "sides swap")
    for _, f in ipairs(FACTORS) do near(b.wheels[w][f], a.wheels[w][f], 1e-9, 1e-12, "wheel " .. w .. " " .. f) end
  end
  for k = 1, 4 do near(b.suspension[k].max_compression, a.suspension[k].max_compression, 1e-9, 0, "susp") end
  check(a.wheels[3].liftoff > 0 and a.suspension[1].bumpstop > 0, "road not violent enough")
end)

---------------------------------------------------------------------------
-- 4. the footprint (§3)
---------------------------------------------------------------------------

test("vref: footprint: exact spline integral, mean and its rate, ends of the road", function()
  -- an irregular track
  local h, dx = {}, 0.1
  for i = 1, 41 do h[i] = 0.01 * math.sin(i * 1.7) + 0.004 * math.cos(i * 0.37) + 0.001 * i end
  local r = V.road { dx = dx, left = h }
  -- Simpson's rule is exact on each cubic piece
  local function simpson(a, b)
    local m = (a + b) / 2
    return (b - a) / 6 * (r:eval(1, a) + 4 * r:eval(1, m) + r:eval(1, b))
  end
  local function quad(x)                 -- ∫_0^x over whole pieces plus the last part
    local s, a = 0, 0
    while a + dx <= x + 1e-12 do s = s + simpson(a, a + dx); a = a + dx end
    if x > a then s = s + simpson(a, x) end
    return s
  end
  for _, xx in ipairs { 0.05, 0.1, 1.234, 2.5, 3.999 } do
    near(r:integral(1, xx), quad(xx), 1e-12, 1e-16, "integral to " .. xx)
  end
  local xend = r.length
  -- past the end the last height continues; before the start 0
  near(r:integral(1, xend + 0.7), quad(xend) + 0.7 * (h[41] - h[1]), 1e-12, 1e-16, "past the end")
  check(r:integral(1, -0.3) == 0, "before the start")
  local m, dm = r:mean(1, 0.05, 0.3)        -- half of the window before x = 0
  near(m, quad(0.2) / 0.3, 1e-12, 1e-16, "mean at the start")
  near(dm, (r:eval(1, 0.2) - 0) / 0.3, 1e-12, 0, "rate at the start")
  m, dm = r:mean(1, xend + 1, 0.3)
  near(m, h[41] - h[1], 1e-13, 0, "mean past the end"); check(dm == 0, "rate past the end %g", dm)
  -- the rate is the derivative of the mean
  for _, X in ipairs { 0.77, 1.91, 3.3 } do
    local mp, mm = r:mean(1, X + 1e-6, 0.3), r:mean(1, X - 1e-6, 0.3)
    local _, rate = r:mean(1, X, 0.3)
    near(rate, (mp - mm) / 2e-6, 0, 1e-6, "rate at " .. X)
  end
  -- on a straight track (splines are exact on lines) the mean is the centre height
  local line = {}
  for i = 1, 41 do line[i] = 0.02 * (i - 1) * dx end
  local rl = V.road { dx = dx, left = line }
  for _, X in ipairs { 0.5, 2.0, 3.7 } do
    local mm, rate = rl:mean(1, X, 0.3)
    near(mm, 0.02 * X, 1e-12, 1e-16, "line mean"); near(rate, 0.02, 1e-12, 0, "line rate")
  end
end)

test("vref: footprint in a run: a short footprint approaches the point follower; 0.3 m softens a step", function()
  local x, L, R, dx = cases.bumpy(0.3)
  local o = { speed = 60, warmup = 1.0005, duration = 3 }
  local road = V.road { dx = dx, left = L, right = R }
  local point = V.simulate(cases.rigid3fp(0), road, o)
  local tiny = V.simulate(cases.rigid3fp(1e-3), road, o)
  for w = 1, 6 do
    for _, f in ipairs { "dlc", "kdmin", "kdmax_peak" } do
      near(tiny.wheels[w][f], point.wheels[w][f], 1e-5, 1e-6, "wheel " .. w .. " " .. f)
    end
  end
  check(point.axles[2].Fs == point.wheels[3].Fs + point.wheels[4].Fs + point.wheels[5].Fs + point.wheels[6].Fs,
    "axle 2 = the four tandem tyres")
  -- over the steps the 0.3 m footprint lowers the peaks
  local sx, sL, sR, sdx = cases.steps()
  local sroad = V.road { dx = sdx, left = sL, right = sR }
  local so = { speed = 60, warmup = 1.0005, duration = 3.0005 }
  local p0, p3 = V.simulate(cases.rigid3fp(0), sroad, so), V.simulate(cases.rigid3fp(0.3), sroad, so)
  for w = 1, 6, 2 do
    check(p3.wheels[w].kdmax_peak < p0.wheels[w].kdmax_peak, "wheel %d: peak %g with footprint, %g without",
      w, p3.wheels[w].kdmax_peak, p0.wheels[w].kdmax_peak)
  end
  check(p3.wheels[1].liftoff > 0 and p3.suspension[3].bumpstop > 0, "the step run has no lift-off or bump stop")
end)
