-- test_linear.lua — linear analysis (t:modes, t:frf, spectral.dlc) against
-- closed forms, the time-domain simulation and the paper's truck's known
-- frequencies (vrsh-model(7), LINEAR ANALYSIS and NUMERICS).

-- complex numbers as {re, im}
local function cadd(a, b) return { a[1] + b[1], a[2] + b[2] } end
local function cmul(a, b) return { a[1] * b[1] - a[2] * b[2], a[1] * b[2] + a[2] * b[1] } end
local function cdiv(a, b)
  local d = b[1] * b[1] + b[2] * b[2]
  return { (a[1] * b[1] + a[2] * b[2]) / d, (a[2] * b[1] - a[1] * b[2]) / d }
end
local function cabs(a) return math.sqrt(a[1] * a[1] + a[2] * a[2]) end

test("t:modes: the paper's truck's undamped frequencies (vrsh-model(7), 1.09 .. 20.87 Hz)", function()
  local want = { 1.09, 1.54, 1.56, 2.00, 7.81, 9.37, 10.65, 11.50, 11.99, 13.01, 13.31, 17.60, 18.92, 20.87 }
  local m = truck.new():modes()
  check(#m == 14, "%d modes", #m)
  for i, f in ipairs(want) do near(m[i].f, f, 0, 0.01, "mode " .. i) end
  -- the walking-beam pitch modes: damped by the tyres only
  check(m[7].dominant == "bogie2 pitch" and m[8].dominant == "bogie3 pitch", "dominant %s / %s", m[7].dominant, m[8].dominant)
  near(m[7].zeta, 0.045, 0, 0.005, "bogie2 pitch zeta")
  check(m[7].shape["bogie2.theta"] == 1, "shape normalised to its largest component")
  for _, x in pairs(m[7].shape) do check(math.abs(x) <= 1, "shape component %g > 1", x) end
  check(tostring(m):find("bogie2 pitch", 1, true), "print(modes) shows a table")
  -- mirror symmetry: roll modes have no bounce, bounce modes no roll
  near(m[3].shape["trailer.phi"], 0, 0, 1e-9, "trailer bounce has no roll")
end)

-- the quarter truck's parameters and its 2-DOF closed forms
local function quarter()
  local t = truck.new("quarter", { mu = 0 })
  local p = t:params()
  return t, p.M, p.m, p.K, p.C, p.KT, p.CT
end

test("t:modes and t:frf of the quarter truck equal their closed forms", function()
  local t, ms, mu, k, c, kt, ct = quarter()
  -- undamped: ms mu w^4 - (k mu + (k + kt) ms) w^2 + k kt = 0
  local b, cc = -(k * mu + (k + kt) * ms) / (ms * mu), k * kt / (ms * mu)
  local d = math.sqrt(b * b - 4 * cc)
  local w1, w2 = math.sqrt((-b - d) / 2), math.sqrt((-b + d) / 2)
  local m = t:modes()
  near(m[1].f, w1 / (2 * math.pi), 1e-10, 0, "body mode")
  near(m[2].f, w2 / (2 * math.pi), 1e-10, 0, "wheel-hop mode")
  check(m[1].dominant == "body bounce" and m[2].dominant == "axle bounce", "dominant")
  -- damped: the roots of det(K - l^2 M + ... ) = 0 would need a quartic; instead
  -- the response: ms xs'' = -k (xs - xu) - c (xs' - xu'), mu xu'' = ... + kt (r - xu) + ct (r' - xu')
  local fs = { 0.7, 1.9, 5, 12.4, 25 }
  local h = t:frf { speed = 72, f = fs, input = "left" }
  for i, f in ipairs(fs) do
    local w = 2 * math.pi * f
    local zs, zt = { k, w * c }, { kt, w * ct }                 -- k + i w c, kt + i w ct
    local a11 = { -w * w * ms + k, w * c }                       -- (zs - w^2 ms) Xs - zs Xu = 0
    local a22 = { -w * w * mu + k + kt, w * (c + ct) }          -- -zs Xs + (zs + zt - w^2 mu) Xu = zt
    -- Xu = zt a11 / (a11 a22 - zs^2), Xs = zs Xu / a11
    local det = cadd(cmul(a11, a22), { -cmul(zs, zs)[1], -cmul(zs, zs)[2] })
    local Xu = cdiv(cmul(zt, a11), det)
    local Xs = cdiv(cmul(zs, Xu), a11)
    -- the dynamic wheel force is what accelerates both masses: -w^2 (ms Xs + mu Xu)
    local F = { -w * w * (ms * Xs[1] + mu * Xu[1]), -w * w * (ms * Xs[2] + mu * Xu[2]) }
    near(h.wheels[1].mag[i], cabs(F), 1e-9, 0, "|H| at " .. f .. " Hz")
    near(h.wheels[1].re[i], F[1], 1e-9, 1e-6 * cabs(F), "Re H at " .. f .. " Hz")
    near(h.wheels[1].im[i], F[2], 1e-9, 1e-6 * cabs(F), "Im H at " .. f .. " Hz")
  end
  -- friction as a damper: the same as a larger c
  local tf = truck.new("quarter", { mu = 0.05 })
  local S = tf:static().links[1].force
  local tv = truck.new("quarter", { mu = 0, C = c + 0.05 * S / tf:describe().vmu })
  local a, bv = tf:modes { friction = "viscous" }, tv:modes()
  for i = 1, 2 do near(a[i].zeta, bv[i].zeta, 1e-9, 0, "viscous friction = damper, mode " .. i) end
  near(tf:modes()[1].zeta, m[1].zeta, 1e-12, 0, "friction off ignores mu")
end)

-- amplitude and phase of the steady wheel force of a simulation on a sine
-- road (left track, amplitude A) at frequency f: Fourier coefficients over
-- whole periods after the warm-up
local function sim_response(t, f, v, A, wheel)
  local lambda, dx = v / f, 0.01
  local x, hl, hr = {}, {}, {}
  local taper = 5 * lambda
  for i = 0, math.floor(v * 30 / dx) do
    local xx = i * dx
    local w = xx < taper and 0.5 * (1 - math.cos(math.pi * xx / taper)) or 1
    x[#x + 1], hl[#hl + 1], hr[#hr + 1] = xx, A * w * math.sin(2 * math.pi * xx / lambda), 0
  end
  local res = simulate(t, road.profile { x = x, left = hl, right = hr }, { speed = v * 3.6, warmup = 20 })
  local s, ts, Fs = res:series("F" .. res.wheels[wheel].name), res:series("t"), res.wheels[wheel].Fs
  check(res.wheels[wheel].liftoff == 0, "no lift-off")
  local P = math.floor(1 / f / 1e-3 + 0.5)
  local n = math.floor((#ts - 1) / P) * P
  local a, b = 0, 0
  for i = 1, n do
    local ph = 2 * math.pi * f * ts[i]
    a = a + (s[i] - Fs) * math.cos(ph)
    b = b + (s[i] - Fs) * math.sin(ph)
  end
  -- road h = A sin(k x) = Im(A e^{i w t}) at the front tyre: F = Im(H A e^{iwt})
  -- = |H| A sin(w t + phase): the sine part is |H| A cos(phase), the cosine part |H| A sin(phase)
  local amp = math.sqrt(a * a + b * b) * 2 / n / A
  return amp, math.atan(a, b)
end

test("t:frf against the steady state of simulate on small sine roads (friction off, within 0.5%)", function()
  local t = truck.new("rigid2", { mu1 = 0, mu2 = 0 })
  local v = 20
  for _, f in ipairs { 1.5, 6, 11 } do
    local h = t:frf { speed = v * 3.6, f = { f }, input = "left" }
    for _, w in ipairs { 1, 3 } do
      local amp, phase = sim_response(t, f, v, 1e-3, w)
      local e = h.wheels[w]
      near(amp, e.mag[1], 0.005, 0, string.format("|H| wheel %s at %g Hz", e.name, f))
      local dphi = math.abs((phase - e.phase[1] + math.pi) % (2 * math.pi) - math.pi)
      check(dphi < 0.005, "phase of wheel %s at %g Hz: sim %.4f, frf %.4f", e.name, f, phase, e.phase[1])
    end
  end
end)

test("spectral.dlc against the time-domain DLC of a linear vehicle (6 km of road, within 3%)", function()
  local t = truck.new("rigid2", { mu1 = 0, mu2 = 0 })
  for _, tracks in ipairs { "independent", "identical", "isotropic" } do
    local jobs = {}
    for s = 1, 6 do
      jobs[s] = { truck = t, road = road.iso8608 { class = "C", length = 1000, seed = 10 + s, tracks = tracks },
                  speed = 72, record = false }
    end
    local res = simulate_batch(jobs)
    local sp = spectral.dlc(t, "C", { speed = 72, tracks = tracks })
    check(sp.method == "spectral" and sp.tracks == tracks and #sp.wheels == 4 and #sp.axles == 2, "shape")
    for _, part in ipairs { "wheels", "axles" } do
      for i, e in ipairs(sp[part]) do
        local ms = 0
        for s = 1, #res do
          check(res[s][part][i].liftoff == 0, "lift-off in the linear test")
          ms = ms + res[s][part][i].dlc ^ 2
        end
        near(e.dlc, math.sqrt(ms / #res), 0.03, 0, string.format("%s %s %s", tracks, part, e.name))
        near(e.kdmax, 1 + 1.64 * e.dlc, 1e-15, 0, "kdmax")
      end
    end
  end
  -- a road object: its own spectra
  local r = road.iso8608 { class = "C", length = 3000, seed = 4 }
  local a = spectral.dlc(t, r, { speed = 72 })
  local b = spectral.dlc(t, "C", { speed = 72 })
  near(a.axles[2].dlc, b.axles[2].dlc, 0.06, 0, "the road's Welch spectrum")
end)

test("spectral.dlc: several speeds, classes scale as sqrt(Gd0), errors", function()
  local t = truck.new()
  local list = spectral.dlc(t, "C", { speeds = { 36, 72 } })
  check(#list == 2 and list[2].speed == 72, "one result per speed")
  local d = spectral.dlc(t, "D", { speed = 72 })
  near(d.axles[2].dlc, 2 * list[2].axles[2].dlc, 1e-12, 0, "D has 4x the PSD of C")
  local g = spectral.dlc(t, { Gd0 = 256e-6, w = 2 }, { speed = 72 })
  near(g.axles[2].dlc, list[2].axles[2].dlc, 1e-14, 0, "{Gd0, w} = class C")
  local narrow = spectral.dlc(t, { Gd0 = 256e-6, w = 2, band = { 0.05, 1 } }, { speed = 72 })
  near(narrow.axles[2].dlc, spectral.dlc(t, "C", { speed = 72, band = { 0.05, 1 } }).axles[2].dlc, 1e-14, 0, "band in the road")
  check(narrow.axles[2].dlc < g.axles[2].dlc, "a narrower band has less variance")
  fails("spectral.dlc: option 'speed' %(km/h%) or 'speeds' is required", spectral.dlc, t, "C", {})
  fails("spectral.dlc: road class must be one of A .. H %(got Q%)", spectral.dlc, t, "Q", { speed = 50 })
  fails("spectral.dlc: option 'tracks' must be", spectral.dlc, t, "C", { speed = 50, tracks = "twin" })
  fails("spectral.dlc: unknown option 'sped'", spectral.dlc, t, "C", { sped = 50 })
  fails("truck:frf: option 'speed' %(km/h%) is required", t.frf, t, {})
  fails("truck:frf: option 'input' must be 'left', 'right', 'both' or 'antiphase' %(got 'up'%)", t.frf, t, { speed = 50, input = "up" })
  fails("truck:modes: option 'friction' must be 'off' or 'viscous' %(got 'dry'%)", t.modes, t, { friction = "dry" })
  fails("truck: 'modes' is a method, not a parameter", function() t.modes = 1 end)
end)

test("scenarios/spectral.lua --quick: spectral beside time-domain DLC, written whole", function()
  local d = os.tmpname(); os.remove(d)
  local rc = os.execute((os.getenv("VRSH") or "./vrsh") .. ' -q scenarios/spectral.lua "' .. d .. '" --quick >/dev/null 2>"' .. d .. '.err"')
  check(rc, "the scenario failed: %s", (io.open(d .. ".err") or io.open("/dev/null")):read("a"))
  local f = assert(io.open(d .. "/spectral.csv"))
  local header = f:read("l")
  check(header:find("vehicle,class,speed,axle,dlc_time,dlc_spectral", 1, true), "header %s", header)
  local n, air = 0, 0
  for line in f:lines() do
    n = n + 1
    local veh, cls, _, _, td, sd, _, ratio = line:match("^(%w+),(%a),([%d.]+),(%d+),([%d.e-]+),([%d.e-]+),([%d.e-]+),([%d.e-]+)")
    ratio = tonumber(ratio)
    check(ratio and ratio > 0.5 and ratio < 2.5, "ratio %s in %s", tostring(ratio), line)
    -- the air-sprung vehicle on a smooth road is nearly linear: spectral within 15% of the time domain
    if veh == "tractor6" and cls == "A" then air = air + 1; near(ratio, 1, 0.15, 0, line) end
  end
  f:close()
  check(n == 12 and air == 2, "%d rows", n)
  for _, p in ipairs { "spectral_ratio_quynh2011.png", "spectral_dlc_tractor6.png", "spectral.txt", "spectral.json" } do
    local g = io.open(d .. "/" .. p); check(g, "%s missing", p); if g then g:close() end
  end
  os.execute('rm -rf "' .. d .. '" "' .. d .. '.err"')
end)
