-- test_reference.lua — the independent check of the model (MODEL.md, documented in vrsh-model(7)).
-- tests/ref/model.lua (pure-Lua nonlinear model, RK4, §8 statistics) and
-- tests/ref/linear.lua (linearised M, C, K from the geometry, frequency
-- response, Jacobi eigenvalues) are written from MODEL.md alone.  The first
-- group of tests validates the reference against MODEL.md's own numbers and
-- against itself (linear vs nonlinear, energy, symmetry); the second compares
-- the C simulate() with it.
local here = (arg and arg[1] or "tests/test_reference.lua"):match("^(.*)/[^/]*$") or "."
local ref = dofile(here .. "/ref/model.lua")
local lin = dofile(here .. "/ref/linear.lua")

local NOFRICTION = { mu1 = 0, mu2 = 0, mu3 = 0 }

-- a sampled sine road h_s(x) = A_s·sin(2πx/λ) on both tracks, from x = 0
local function sine_tracks(lambda, AL, AR, length, dx)
  local n = math.floor(length / dx) + 1
  local x, L, R = {}, {}, {}
  for i = 1, n do
    x[i] = (i - 1) * dx
    L[i] = AL * math.sin(2 * math.pi * x[i] / lambda)
    R[i] = AR * math.sin(2 * math.pi * x[i] / lambda)
  end
  return x, L, R
end

-- complex relative error |Z − W| / |W|
local function cerr(Z, W)
  return math.sqrt((Z[1] - W[1]) ^ 2 + (Z[2] - W[2]) ^ 2) / math.sqrt(W[1] ^ 2 + W[2] ^ 2)
end

-- least-squares phasor of the wheel force series s (samples at times t) over
-- the last `periods` whole periods
local function fit_last(t, s, omega, periods, out_dt)
  local n1 = #t
  local n0 = n1 - math.floor(periods * 2 * math.pi / omega / out_dt + 0.5)
  return (lin.fit_sine(t, s, omega, n0, n1))
end

---------------------------------------------------------------------------
-- 1. the reference against MODEL.md's numbers and against itself
---------------------------------------------------------------------------

test("ref: undamped natural frequencies equal vrsh-model(7), NUMERICS", function()
  local want = { 1.09, 1.54, 1.56, 2.00, 7.81, 9.37, 10.65, 11.50, 11.99,
                 13.01, 13.31, 17.60, 18.92, 20.87 }
  local f = lin.frequencies(ref.params())
  check(#f == 14, "%d frequencies", #f)
  for i = 1, 14 do
    check(string.format("%.2f", f[i]) == string.format("%.2f", want[i]),
      "mode %d: %.4f Hz, MODEL.md says %.2f", i, f[i], want[i])
  end
end)

test("ref: static loads equal vrsh-model(7), THE PAPER'S TRUCK and balance forces and moments", function()
  local p = ref.params()
  local st = ref.static(p)
  local want = { 5.23, 7.64, 7.64, 7.68, 7.68 }
  for a = 1, 5 do near(st.axles[a] / p.g / 1000, want[a], 0, 0.005, "axle " .. a .. " (t)") end
  near(st.total / p.g / 1000, 35.87, 0, 0.006, "total (t)")
  near(st.total, (p.M1 + p.M2 + p.mA1 + p.mA2 + p.mA3) * p.g, 1e-12, 0, "sum of loads")
  -- tractor: vertical and pitch balance with S1 at +l1, S2 at −l2, Pk at −l10
  local S1, S2, Pk = st.S[1], st.S[2], st.Pk
  near(S1 + S2, p.M1 * p.g + Pk, 1e-12, 0, "tractor vertical")
  near(S1 * p.l1 - S2 * p.l2 + Pk * p.l10, 0, 0, 1e-9 * S1, "tractor pitch")
  -- semitrailer: S3 at −l6, Pk at +l9
  near(st.S[3] + Pk, p.M2 * p.g, 1e-12, 0, "trailer vertical")
  near(-st.S[3] * p.l6 + Pk * p.l9, 0, 0, 1e-9 * Pk, "trailer pitch")
  local d = ref.distances(p)
  local dw = { 0, 3.542, 4.864, 13.226, 14.548 }
  for a = 1, 5 do near(d[a], dw[a], 0, 5e-4, "d" .. a) end
end)

test("ref: Jacobian of the nonlinear RHS at rest equals the linear M, C, K", function()
  for _, fr in ipairs { false, true } do
    local p = ref.params(fr and {} or NOFRICTION)
    local flat = ref.road { dx = 1, left = { 0, 0, 0 } }
    local inst = ref.instance(p, flat, 10)
    local sys = lin.build(p, { friction = fr })
    local y0, f0 = {}, {}
    for i = 1, 28 do y0[i] = 0 end
    inst.rhs(1, y0, f0)
    for i = 1, 28 do check(f0[i] == 0, "RHS at rest: dy[%d] = %g", i, f0[i]) end
    local worst, scale = 0, 0
    for j = 1, 28 do
      local h = j <= 14 and 1e-7 or 1e-8
      local yp, ym, fp, fm = {}, {}, {}, {}
      for i = 1, 28 do yp[i], ym[i] = 0, 0 end
      yp[j], ym[j] = h, -h
      inst.rhs(1, yp, fp); inst.rhs(1, ym, fm)
      for r = 1, 14 do
        local num = (fp[14 + r] - fm[14 + r]) / (2 * h)
        local want = j <= 14 and -sys.K[r][j] / sys.M[r] or -sys.C[r][j - 14] / sys.M[r]
        worst = math.max(worst, math.abs(num - want))
        scale = math.max(scale, math.abs(want))
      end
    end
    check(worst < 1e-8 * scale, "friction=%s: Jacobian differs by %g (scale %g)",
      tostring(fr), worst, scale)
  end
end)

test("ref: K and M are symmetric positive definite, C symmetric", function()
  local sys = lin.build(ref.params(), { friction = true })
  for i = 1, 14 do
    check(sys.M[i] > 0, "M[%d]", i)
    for j = 1, 14 do
      near(sys.K[i][j], sys.K[j][i], 1e-14, 1e-9, "K asymmetric")
      near(sys.C[i][j], sys.C[j][i], 1e-14, 1e-9, "C asymmetric")
    end
  end
  local ev = lin.jacobi(sys.K)
  check(ev[1] > 0, "K not positive definite: %g", ev[1])
end)

test("ref: at rest on a flat road the state stays exactly 0 for 10 s", function()
  local p = ref.params()
  local flat = ref.road { dx = 0.5, left = { 0, 0, 0, 0 } }
  local res = ref.simulate(p, flat, { speed = 50, warmup = 0, duration = 10, dt = 1e-3,
                                      track_max = true })
  check(res.ymax == 0, "max |q| = %g", res.ymax)
  for w = 1, 10 do
    near(res.wheels[w].dlc, 0, 0, 1e-15, "dlc " .. w)
    near(res.wheels[w].kdmin, 1, 1e-14, 0, "kdmin " .. w)
  end
end)

test("ref: natural cubic spline: exact on lines, accurate on a sine, slope = d/dx value", function()
  local lx, ly = {}, {}
  for i = 1, 11 do lx[i] = (i - 1) * 0.3; ly[i] = 0.02 * (i - 1) * 0.3 end
  local r = ref.road { x = lx, left = ly }
  for _, x in ipairs { 0.05, 0.9, 1.37, 2.99 } do
    local h, s = r:eval(1, x)
    near(h, 0.02 * x, 1e-12, 1e-15, "line h"); near(s, 0.02, 1e-12, 0, "line slope")
  end
  local _, L = sine_tracks(4, 0.01, 0.01, 40, 0.1)
  r = ref.road { dx = 0.1, left = L }
  for _, x in ipairs { 5.03, 17.777, 31.2 } do
    local h, s = r:eval(1, x)
    near(h, 0.01 * math.sin(2 * math.pi * x / 4), 0, 2e-8, "sine h at " .. x)
    near(s, 0.01 * 2 * math.pi / 4 * math.cos(2 * math.pi * x / 4), 0, 2e-6, "sine slope at " .. x)
    local hp, hm = r:eval(1, x + 1e-6), r:eval(1, x - 1e-6)
    near(s, (hp - hm) / 2e-6, 0, 1e-7, "slope vs difference")
  end
  -- vrsh-model(7), ROAD INPUT: 0 before the start, last height with slope 0 past the end
  local h, s = r:eval(1, -3); check(h == 0 and s == 0, "x < 0: %g %g", h, s)
  h, s = r:eval(1, 1e3); check(h == L[#L] and s == 0, "past the end: %g %g", h, s)
  -- shift: a track that does not start at 0 is shifted to h(0) = 0
  r = ref.road { dx = 1, left = { 0.5, 0.6, 0.4 } }
  h = r:eval(1, 2); near(h, -0.1, 1e-12, 0, "shifted last sample")
end)

-- a few speeds/wavelengths: near the body modes (1.5 Hz), the walking-beam
-- pitch resonance (10.65 Hz), the tandem filter (~50 km/h) and off-resonance.
local SINE_CASES = {
  { speed = 72, lambda = 13.3 },   -- 1.50 Hz, body
  { speed = 72, lambda = 1.878 },  -- 10.65 Hz, walking-beam pitch
  { speed = 50, lambda = 1.3 },    -- 10.68 Hz at the tandem-filter speed
  { speed = 30, lambda = 3.0 },    -- 2.78 Hz
  { speed = 90, lambda = 2.2 },    -- 11.36 Hz
}

test("ref: RK4 time response on a sine road = frequency-domain solution (1e-4)", function()
  -- mu = 0: the nonlinear model is then exactly linear while wheels stay on
  -- the road and Δ < fd (1 mm left, 0.4 mm right: roll is excited too).
  local p = ref.params(NOFRICTION)
  for _, c in ipairs(SINE_CASES) do
    local v = c.speed / 3.6
    local T = 10
    local _, L, R = sine_tracks(c.lambda, 1e-3, 4e-4, v * T + 20, c.lambda / 60)
    local road = ref.road { dx = c.lambda / 60, left = L, right = R }
    local res = ref.simulate(p, road, { speed = c.speed, warmup = 0, duration = T, dt = 1e-3,
                                        record = true })
    local fr = lin.response(p, { speed = c.speed, wavelength = c.lambda, left = 1e-3, right = 4e-4 })
    for w = 1, 10 do
      local Z = fit_last(res.record.t, res.record[w], fr.omega, math.floor(2.5 * v / c.lambda), 1e-3)
      local e = cerr(Z, fr.F[w])
      check(e < 1e-4, "%g km/h, λ %g m, wheel %s: error %.3g", c.speed, c.lambda, ref.WHEEL_NAMES[w], e)
    end
  end
end)

test("ref: with friction, a 10 µm sine follows the friction-linearised response (1e-4)", function()
  -- mu·(S/2)·tanh(Δ̇/vmu) ≈ mu·(S/2)/vmu·Δ̇ for |Δ̇| << vmu = 1 cm/s; a 10 µm
  -- road keeps |Δ̇| ≤ ~0.1 mm/s here (checked below).
  local p = ref.params()
  for _, c in ipairs { SINE_CASES[1], SINE_CASES[2], SINE_CASES[4] } do
    local v = c.speed / 3.6
    local T = 10
    local _, L, R = sine_tracks(c.lambda, 1e-5, 4e-6, v * T + 20, c.lambda / 60)
    local road = ref.road { dx = c.lambda / 60, left = L, right = R }
    local maxDd = 0
    local res = ref.simulate(p, road, { speed = c.speed, warmup = 0, duration = T, dt = 1e-3, record = true,
      observe = function(_, _, inst)
        for k = 1, 6 do maxDd = math.max(maxDd, math.abs(inst.Dd[k])) end
      end })
    check(maxDd < 0.02 * p.vmu, "|dΔ/dt| reaches %g m/s", maxDd)
    local fr = lin.response(p, { speed = c.speed, wavelength = c.lambda, left = 1e-5, right = 4e-6,
                                 friction = true })
    for w = 1, 10 do
      local Z = fit_last(res.record.t, res.record[w], fr.omega, math.floor(2.5 * v / c.lambda), 1e-3)
      local e = cerr(Z, fr.F[w])
      check(e < 1e-4, "%g km/h, λ %g m, wheel %s: error %.3g", c.speed, c.lambda, ref.WHEEL_NAMES[w], e)
    end
  end
end)

test("ref: undamped energy is conserved through lift-off and bump-stop contact", function()
  local p = ref.params { C1 = 0, C2 = 0, C3 = 0, CT1 = 0, CT2 = 0, CT3 = 0, CT4 = 0, CT5 = 0,
                         Ck = 0, mu1 = 0, mu2 = 0, mu3 = 0 }
  local sys = lin.build(p)
  local st = ref.static(p)
  local KT = { p.KT1, p.KT2, p.KT3, p.KT4, p.KT5 }
  local Kg = { p.K1, p.K1, p.K2, p.K2, p.K3, p.K3 }
  local Kbs = { p.Kbs1, p.Kbs1, p.Kbs2, p.Kbs2, p.Kbs3, p.Kbs3 }
  local fd = { p.fd1, p.fd1, p.fd2, p.fd2, p.fd3, p.fd3 }
  local flat = ref.road { dx = 1, left = { 0, 0 } }
  -- dropped from 5 cm (above the static tyre compressions) with a push down
  local y0 = {}
  for i = 1, 28 do y0[i] = 0 end
  y0[1], y0[2], y0[3], y0[4], y0[6], y0[7], y0[9], y0[12] = 0.05, 0.01, 0.02, 0.05, 0.01, 0.05, 0.05, 0.05
  y0[15], y0[18], y0[22] = -1.0, -0.8, 0.5
  local drift = {}
  for _, dt in ipairs { 1e-3, 2.5e-4 } do
    local E0, emax, nlift, nbs, tmp = nil, 0, 0, 0, {}
    local function energy(t, y, inst)
      inst.rhs(t, y, tmp)              -- refresh inst.D at (t, y)
      local E = 0
      for i = 1, 14 do E = E + 0.5 * sys.M[i] * y[14 + i] ^ 2 end
      for k = 1, 6 do
        local D = inst.D[k]
        E = E + 0.5 * Kg[k] * D * D
        if D > fd[k] then E = E + 0.5 * Kbs[k] * (D - fd[k]) ^ 2; nbs = nbs + 1 end
      end
      for _, sg in ipairs { 1, -1 } do
        local wt = y[1] - p.l10 * y[2] + sg * p.bk * y[3]
        local ws = y[4] + p.l9 * y[5] + sg * p.bk * y[6]
        E = E + 0.5 * p.Kk * (wt - ws) ^ 2
      end
      for w = 1, 10 do         -- tyre potential ½KTδ² (δ > 0) plus the preload's F_S·ξ
        local wh, xi = sys.wheels[w], 0
        for i = 1, 14 do xi = xi + wh.e[i] * y[i] end
        local a = wh.axle
        local del = st.FS[a] / KT[a] - xi
        if del > 0 then E = E + 0.5 * KT[a] * del * del else nlift = nlift + 1 end
        E = E + st.FS[a] * xi
      end
      E0 = E0 or E
      emax = math.max(emax, math.abs(E - E0))
    end
    ref.simulate(p, flat, { speed = 36, warmup = 0, duration = 3, dt = dt, y0 = y0, observe = energy })
    check(nlift > 0.05 * 3 / dt and nbs > 0.02 * 3 / dt, "no lift-off (%d) or bump stop (%d)", nlift, nbs)
    drift[#drift + 1] = emax / E0
  end
  check(drift[1] < 1e-3 and drift[2] < 1.5e-4 and drift[2] < drift[1] / 4,
    "energy drift %.3g (dt 1 ms), %.3g (dt 0.25 ms)", drift[1], drift[2])
end)

-- the deterministic nonlinear road: a few sines per track and a 16 cm cosine
-- bump (2 m long) at x = 30 m (left) / 31 m (right, 80 %): at 60 km/h every
-- wheel leaves the road and four suspension sides touch their stoppers
local function bumpy_tracks()
  local dx, n = 0.02, 4002   -- 80.02 m: the default end 4.8012 s falls between samples
  local x, L, R = {}, {}, {}
  local function bump(xx, x0, h, lb)
    if xx > x0 and xx < x0 + lb then return h / 2 * (1 - math.cos(2 * math.pi * (xx - x0) / lb)) end
    return 0
  end
  for i = 1, n do
    local xx = (i - 1) * dx
    x[i] = xx
    L[i] = 0.004 * math.sin(2 * math.pi * xx / 7.3) + 0.003 * math.sin(2 * math.pi * xx / 2.1 + 1)
      + 0.002 * math.sin(2 * math.pi * xx / 1.13 + 2) + bump(xx, 30, 0.16, 2)
    R[i] = 0.005 * math.sin(2 * math.pi * xx / 5.9 + 0.5) + 0.002 * math.sin(2 * math.pi * xx / 1.7 + 2)
      + 0.0015 * math.sin(2 * math.pi * xx / 0.93) + bump(xx, 31, 0.128, 2)
  end
  return x, L, R, dx
end

test("ref: symmetric road gives zero roll; mirrored road mirrors the result", function()
  local p = ref.params()
  local _, L, R, dx = bumpy_tracks()
  local same = ref.simulate(p, ref.road { dx = dx, left = L, right = L },
    { speed = 60, warmup = 1.0005, duration = 3, dt = 1e-3 })
  -- zero up to the rounding of the L + R sums (bounce is ~1e-2 m here)
  for _, i in ipairs { 3, 6, 8, 11, 14, 17, 20, 22, 25, 28 } do
    check(math.abs(same.y[i]) < 1e-14, "roll y[%d] = %g", i, same.y[i])
  end
  for a = 1, 5 do
    for _, f in ipairs { "dlc", "kdmin", "kdmax_peak", "liftoff" } do
      near(same.wheels[2 * a][f], same.wheels[2 * a - 1][f], 1e-12, 1e-14, "axle " .. a .. " R vs L " .. f)
    end
  end
  local o = { speed = 60, warmup = 1.0005, duration = 3, dt = 1e-3 }
  local a = ref.simulate(p, ref.road { dx = dx, left = L, right = R }, o)
  local b = ref.simulate(p, ref.road { dx = dx, left = R, right = L }, o)
  for w = 1, 10 do
    local m = w % 2 == 1 and w + 1 or w - 1
    for _, f in ipairs { "dlc", "kdmin", "kdmax_peak", "nu", "liftoff" } do
      near(b.wheels[m][f], a.wheels[w][f], 1e-9, 1e-12, ref.WHEEL_NAMES[w] .. " " .. f)
    end
  end
  check(a.wheels[3].liftoff > 0 and a.suspension[1].bumpstop > 0, "road not violent enough")
end)

test("ref: RK4 error falls ~16x when the step is halved", function()
  -- mu = 0 and a smooth (sine) road: no kinks to spoil the order
  local p = ref.params(NOFRICTION)
  local _, L, R = sine_tracks(1.878, 1e-3, 4e-4, 80, 1.878 / 60)
  local road = ref.road { dx = 1.878 / 60, left = L, right = R }
  local function run(dt)
    return ref.simulate(p, road, { speed = 72, warmup = 0, duration = 2, dt = dt, out_dt = 4e-3 }).y
  end
  local y1, y2, y4 = run(4e-3 / 2), run(4e-3 / 4), run(4e-3 / 16)
  local e1, e2 = 0, 0
  for i = 1, 28 do
    e1 = math.max(e1, math.abs(y1[i] - y4[i])); e2 = math.max(e2, math.abs(y2[i] - y4[i]))
  end
  local ratio = e1 / e2
  check(ratio > 12 and ratio < 20, "error ratio %.2f (%.3g / %.3g)", ratio, e1, e2)
end)

---------------------------------------------------------------------------
-- 2. the C simulate() against the reference
---------------------------------------------------------------------------
local function need_api()
  check(type(simulate) == "function" and type(truck) == "table" and type(truck.new) == "function"
    and type(road) == "table" and type(road.profile) == "function",
    "simulate() not available yet (simulate = %s, truck.new = %s, road.profile = %s)",
    type(simulate), type(truck and truck.new), type(road and road.profile))
end

local WHEEL_FIELDS = { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "liftoff" }

test("simulate: truck.new() parameters and t:static() equal the reference (§3, §4)", function()
  need_api()
  for _, over in ipairs { {}, { l3 = 0.5, l4 = 0.8, l7 = 0.7, l8 = 0.6, M2 = 20000, l10 = 3.0 } } do
    local t = truck.new(over)
    local p = ref.params(over)
    local cp = t:params()
    for k, v in pairs(p) do
      check(cp[k] ~= nil, "t:params() lacks %s", k)
      near(cp[k], v, 1e-15, 0, k)
    end
    for k in pairs(cp) do check(p[k] ~= nil, "t:params() has %s, not in vrsh-model(7), THE PAPER'S TRUCK", k) end
    local st, rs = t:static(), ref.static(p)
    for w = 1, 10 do near(st.wheels[w], rs.wheels[w], 1e-12, 0, "static wheel " .. w) end
    for a = 1, 5 do near(st.axles[a], rs.axles[a], 1e-12, 0, "static axle " .. a) end
    near(st.kingpin, rs.kingpin, 1e-12, 0, "kingpin")
    near(st.total, rs.total, 1e-12, 0, "total")
  end
end)

-- steady-state wheel-force phasors of simulate() on a sine road
local function c_phasors(t, c, A, T, opts)
  local v = c.speed / 3.6
  local x, L, R = sine_tracks(c.lambda, A, 0.4 * A, v * T + 20, c.lambda / 60)
  local o = { speed = c.speed, warmup = 0.0005, duration = T, record = true }
  for k, val in pairs(opts or {}) do o[k] = val end
  local res = simulate(t, road.profile { x = x, left = L, right = R }, o)
  local ts = res:series("t")
  local Z = {}
  for w = 1, 10 do
    local s = res:series("F" .. ref.WHEEL_NAMES[w])
    check(#s == #ts and #s > 1000, "series F%s: %d samples, t: %d", ref.WHEEL_NAMES[w], #s, #ts)
    Z[w] = fit_last(ts, s, 2 * math.pi * v / c.lambda, math.floor(2.5 * v / c.lambda), ts[2] - ts[1])
  end
  return Z
end

test("simulate: linear regime (mu = 0, 1 mm sine) = frequency-domain solution within 1%", function()
  need_api()
  local p = ref.params(NOFRICTION)
  local t = truck.new(NOFRICTION)
  local worst, where = 0, ""
  for _, c in ipairs(SINE_CASES) do
    local fr = lin.response(p, { speed = c.speed, wavelength = c.lambda, left = 1e-3, right = 4e-4 })
    local Z = c_phasors(t, c, 1e-3, 10)
    for w = 1, 10 do
      local W = fr.F[w]
      local amp = math.sqrt(Z[w][1] ^ 2 + Z[w][2] ^ 2) / math.sqrt(W[1] ^ 2 + W[2] ^ 2) - 1
      check(math.abs(amp) < 0.01, "%g km/h, λ %g m, wheel %s: amplitude off by %.3g%%",
        c.speed, c.lambda, ref.WHEEL_NAMES[w], 100 * amp)
      local e = cerr(Z[w], W)
      if e > worst then worst, where = e, string.format("%g km/h λ %g %s", c.speed, c.lambda, ref.WHEEL_NAMES[w]) end
    end
  end
  check(worst < 0.01, "complex (amplitude and phase) error %.3g at %s", worst, where)
end)

test("simulate: linear regime with friction (10 µm sine, friction slope as damping) within 1%", function()
  -- mu·(S/2)·tanh(Δ̇/vmu) ≈ mu·(S/2)/vmu·Δ̇ when |Δ̇| << vmu = 1 cm/s: a 10 µm
  -- road keeps |Δ̇| ≈ 0.1 mm/s (checked in the reference self-test).
  need_api()
  local p = ref.params()
  local t = truck.new()
  for _, c in ipairs { SINE_CASES[1], SINE_CASES[2], SINE_CASES[4] } do
    local fr = lin.response(p, { speed = c.speed, wavelength = c.lambda, left = 1e-5, right = 4e-6,
                                 friction = true })
    local Z = c_phasors(t, c, 1e-5, 10)
    for w = 1, 10 do
      local e = cerr(Z[w], fr.F[w])
      check(e < 0.01, "%g km/h, λ %g m, wheel %s: complex error %.3g", c.speed, c.lambda,
        ref.WHEEL_NAMES[w], e)
    end
  end
end)

-- the nonlinear comparison road, its C and reference runs (cached)
local NL = { speed = 60, warmup = 1.0005, duration = 4 }
local nl_cache = {}
local function nl_ref(dt)
  if not nl_cache[dt] then
    local _, L, R, dx = bumpy_tracks()
    nl_cache[dt] = ref.simulate(ref.params(), ref.road { dx = dx, left = L, right = R },
      { speed = NL.speed, warmup = NL.warmup, duration = NL.duration, dt = dt, out_dt = 1e-3,
        record = true })
  end
  return nl_cache[dt]
end
local function nl_c(opts)
  local x, L, R = bumpy_tracks()
  local o = { speed = NL.speed, warmup = NL.warmup, duration = NL.duration, out_dt = 1e-3 }
  for k, v in pairs(opts) do o[k] = v end
  return simulate(truck.new(), road.profile { x = x, left = L, right = R }, o)
end

-- compare every §8 factor of two results; tol = { rel =, abs =, pct =, share = }
local function compare_factors(c, r, tol, label)
  local bad = {}
  local function cmp(what, got, want, rtol, atol)
    if type(got) ~= "number" or not (math.abs(got - want) <= atol + rtol * math.abs(want)) then
      bad[#bad + 1] = string.format("%s = %.10g, reference %.10g (diff %.3g)", what, got or 0 / 0, want,
        (got or 0 / 0) - want)
    end
  end
  for w = 1, 10 do
    local cw, rw = c.wheels[w], r.wheels[w]
    check(cw.name == rw.name and cw.axle == rw.axle and cw.side == rw.side,
      "wheel %d is %s/%s/%s", w, tostring(cw.name), tostring(cw.axle), tostring(cw.side))
    for _, f in ipairs(WHEEL_FIELDS) do
      local at = f == "liftoff" and tol.share or tol.abs
      cmp("wheel " .. rw.name .. " " .. f, cw[f], rw[f], tol.rel, at)
    end
    cmp("wheel " .. rw.name .. " kd_p05", cw.kd_p05, rw.kd_p05, 0, tol.pct)
    cmp("wheel " .. rw.name .. " kd_p95", cw.kd_p95, rw.kd_p95, 0, tol.pct)
  end
  for a = 1, 5 do
    local ca, ra = c.axles[a], r.axles[a]
    for _, f in ipairs(WHEEL_FIELDS) do
      local at = f == "liftoff" and tol.share or tol.abs
      cmp("axle " .. a .. " " .. f, ca[f], ra[f], tol.rel, at)
    end
    cmp("axle " .. a .. " kd_p05", ca.kd_p05, ra.kd_p05, 0, tol.pct)
    cmp("axle " .. a .. " kd_p95", ca.kd_p95, ra.kd_p95, 0, tol.pct)
  end
  for k = 1, 6 do
    local cs, rs = c.suspension[k], r.suspension[k]
    cmp("suspension " .. ref.SUSP_NAMES[k] .. " bumpstop", cs.bumpstop, rs.bumpstop, 0, tol.share)
    cmp("suspension " .. ref.SUSP_NAMES[k] .. " max_compression", cs.max_compression,
      rs.max_compression, tol.rel, tol.abs * 0.1)
  end
  check(#bad == 0, "%s: %d differences:\n  %s", label, #bad, table.concat(bad, "\n  "))
end

-- first time the C and reference force records differ by more than tol (N)
local function first_divergence(c, r, tol)
  local ts = c:series("t")
  local idx = {}
  for i, t in ipairs(r.record.t) do idx[string.format("%.6f", t)] = i end
  for w = 1, 10 do
    local s = c:series("F" .. ref.WHEEL_NAMES[w])
    for i = 1, #ts do
      local j = idx[string.format("%.6f", ts[i])]
      if j and math.abs(s[i] - r.record[w][j]) > tol then
        return string.format("t = %.3f s, wheel %s: %.6g vs reference %.6g", ts[i], ref.WHEEL_NAMES[w],
          s[i], r.record[w][j])
      end
    end
  end
  return "none"
end

test("simulate: nonlinear road, rk4 dt = 1 ms = reference RK4 to 1e-6 (lift-off, bump stops)", function()
  need_api()
  local r = nl_ref(1e-3)
  check(r.wheels[3].liftoff > 0 and r.axles[1].kdmin == 0 and r.suspension[1].bumpstop > 0
    and r.suspension[3].bumpstop > 0, "the road does not reach lift-off and the bump stops")
  local c = nl_c { method = "rk4", dt = 1e-3, record = true }
  local ok, err = pcall(compare_factors, c, r, { rel = 1e-6, abs = 1e-9, pct = 2e-3, share = 1e-12 },
    "rk4 1 ms")
  if not ok then error(err .. "\n  first force difference > 1 N: " .. first_divergence(c, r, 1), 0) end
  -- same method, same step: the force histories agree to rounding (measured 2e-9 N)
  local ts = c:series("t")
  check(#ts == #r.record.t, "record has %d samples, reference %d", #ts, #r.record.t)
  local worst = 0
  for w = 1, 10 do
    local s = c:series("F" .. ref.WHEEL_NAMES[w])
    for i = 1, #ts do
      near(ts[i], r.record.t[i], 1e-12, 0, "sample time")
      worst = math.max(worst, math.abs(s[i] - r.record[w][i]))
    end
  end
  check(worst < 1e-6, "wheel forces differ by up to %g N; %s", worst, first_divergence(c, r, 1e-6))
  near(c.duration, NL.duration, 1e-12, 0, "res.duration")
  near(c.speed, NL.speed, 1e-12, 0, "res.speed")
end)

test("simulate: nonlinear road, default and adaptive methods = converged reference (1e-3)", function()
  need_api()
  local r = nl_ref(2.5e-4)
  -- measured (this road): default 1.5e-4 on dlc, 3e-4 on kdmax_peak; rkf45/rkck/rk8pd
  -- at rtol 1e-8 within 1.5e-4 of RK4 at 0.25 ms (that is the reference's own error)
  local tol = { rel = 1e-3, abs = 1.5e-3, pct = 2e-3, share = 1e-3 }
  compare_factors(nl_c {}, r, tol, "default method")
  for _, m in ipairs { "rkf45", "rkck", "rk8pd" } do
    compare_factors(nl_c { method = m, rtol = 1e-8, atol = 1e-10 }, r, tol, m)
  end
end)

test("simulate: default warm-up d5/v + 2 s and default end (front axle at the road end)", function()
  need_api()
  local x, L, R, dx = bumpy_tracks()
  local speed = 60
  local c = simulate(truck.new(), road.profile { x = x, left = L, right = R },
    { speed = speed, method = "rk4", dt = 1e-3 })
  local p = ref.params()
  local r = ref.simulate(p, ref.road { dx = dx, left = L, right = R }, { speed = speed, dt = 1e-3 })
  near(r.warmup, ref.distances(p)[5] / (speed / 3.6) + 2, 1e-15, 0, "reference warm-up")
  near(c.duration, (#x - 1) * dx / (speed / 3.6), 1e-9, 0, "res.duration")
  near(c.distance, (#x - 1) * dx, 1e-9, 0, "res.distance")
  compare_factors(c, r, { rel = 1e-6, abs = 1e-9, pct = 2e-3, share = 1e-12 }, "defaults")
end)

test("simulate: modified truck (overrides, family multipliers, dt 0.5 ms, out_dt 2 ms) = reference", function()
  -- every length and half-width different, so a swapped l3/l4, b2/b3 or bk shows
  need_api()
  local x, L, R, dx = bumpy_tracks()
  local over = { l3 = 0.55, l4 = 0.75, l7 = 0.70, l8 = 0.62, b1 = 1.0, b2 = 0.9, b3 = 1.05, bk = 0.4,
                 l1 = 0.9, l10 = 3.0, Icy = 2.5e4, I2y = 650, Kk = 5e6, Ck = 3e4, fd2 = 0.05, CT3 = 3000 }
  local scale = { KT = 1.5, K = 2, mu = 0.5, C = 0.8, M = 1.1, m = 0.9 }
  local t = truck.new(over):scale(scale)
  local p = ref.params(over, scale)
  local cp = t:params()
  for k, v in pairs(p) do near(cp[k], v, 1e-14, 0, "scaled parameter " .. k) end
  local o = { speed = 90, warmup = 0.8005, duration = 3.2005, method = "rk4", dt = 5e-4, out_dt = 2e-3 }
  local c = simulate(t, road.profile { x = x, left = L, right = R }, o)
  local r = ref.simulate(p, ref.road { dx = dx, left = L, right = R }, o)
  check(r.nsamples == 1200, "reference took %d samples", r.nsamples)
  compare_factors(c, r, { rel = 1e-6, abs = 1e-9, pct = 2e-3, share = 1e-12 }, "modified truck")
end)

test("simulate: ISO 8608 class C and E roads (road.iso8608 samples), rk4 1 ms = reference", function()
  -- the reference interpolates the generated samples with its own spline
  need_api()
  local p = ref.params()
  for _, c in ipairs { { class = "C", speed = 72, seed = 3 }, { class = "E", speed = 40, seed = 5 } } do
    local r = road.iso8608 { class = c.class, length = 150, dx = 0.05, seed = c.seed }
    local x, L, R = r:samples()
    local rr = ref.road { x = x, left = L, right = R }
    for _, xx in ipairs { 0.01, 33.333, 97.1234, 149.99 } do
      local hl, hr, sl, sr = r:eval(xx)
      local ml, msl = rr:eval(1, xx)
      local mr, msr = rr:eval(2, xx)
      near(hl, ml, 0, 1e-12, "left height at " .. xx); near(hr, mr, 0, 1e-12, "right height at " .. xx)
      near(sl, msl, 0, 1e-10, "left slope at " .. xx); near(sr, msr, 0, 1e-10, "right slope at " .. xx)
    end
    local o = { speed = c.speed, warmup = 2.0005, method = "rk4", dt = 1e-3, out_dt = 1e-3 }
    local res = simulate(truck.new(), r, o)
    local want = ref.simulate(p, rr, o)
    compare_factors(res, want, { rel = 1e-6, abs = 1e-9, pct = 2e-3, share = 1e-12 },
      "class " .. c.class .. " at " .. c.speed .. " km/h")
    if c.class == "E" then check(want.wheels[3].liftoff > 0, "class E at 40 km/h: no lift-off") end
  end
end)
