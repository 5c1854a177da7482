-- test_run_options.lua — what a run covers and keeps: the cover (an event
-- road's default covers every axle over the event; random roads keep the
-- paper's), thinned records, acceleration points and their ride comfort
-- after ISO 2631-1, and the warning for a big record.

-- a sine road: heights amp * sin(2 pi x / wl) on both tracks, after a flat metre
local function sine_road(len, wl, amp)
  local x, h = {}, {}
  for i = 0, math.floor(len / 0.05) do
    local xi = i * 0.05
    x[#x + 1] = xi
    h[#h + 1] = xi < 2 and 0 or amp * math.sin(2 * math.pi * (xi - 2) / wl)
  end
  return road.profile { x = x, h = h }
end

test("an event road's default cover: every axle over the event and settled", function()
  local t = truck.new()
  local b = road.bump { height = 0.05 }                       -- 10 m flat, 0.5 m bump, 20 m flat
  local res = simulate(t, b, { speed = 60 })
  local d5 = t:distances()[5]
  check(res.cover == "event" and res.warmup == 0, "cover %s, warm-up %g", res.cover, res.warmup)
  near(res.duration, (b:length() + d5) / (60 / 3.6) + 2, 1e-12, 0, "duration: the rear axle at the end, 2 s more")
  -- every axle met the bump: each one's peak is well above its static load
  for a = 1, 5 do
    check(res.axles[a].kdmax_peak > 1.3, "axle %d never met the bump (kdmax_peak %g)", a, res.axles[a].kdmax_peak)
  end
  -- and settled: the last half second of the record is static within 1 %
  local F = res:series("F5L")
  local Fs = res.wheels[9].Fs
  for i = #F - 500, #F do check(math.abs(F[i] / Fs - 1) < 0.01, "axle 5 not settled: %g at the end", F[i] / Fs) end
  -- any vehicle: the 6-axle tractor too
  local t6 = truck.new("tractor6")
  local r6 = simulate(t6, b, { speed = 60, record = false })
  for a = 1, #r6.axles do check(r6.axles[a].kdmax_peak > 1.2, "tractor6 axle %d missed the bump", a) end
  -- a flat road, a profile with a flat first metre: events; a random road and a sum with one: the paper's
  check(simulate(t, road.flat { length = 100 }, { speed = 50, record = false }).cover == "road", "flat road: nothing to cover")
  check(simulate(t, sine_road(100, 5, 0.001), { speed = 50, record = false }).cover == "event", "flat lead-in")
  local rr = road.iso8608 { length = 200 }
  local rres = simulate(t, rr, { speed = 72, record = false })
  check(rres.cover == "road", "random road cover %s", rres.cover)
  near(rres.warmup, d5 / 20 + 2, 1e-12, 0, "the paper's warm-up")
  near(rres.duration, 200 / 20, 1e-12, 0, "the paper's end")
  check(simulate(t, rr + road.bump { height = 0.02, at = 100, total = 200 }, { speed = 72, record = false }).cover == "road",
    "a random road with a bump keeps the paper's cover")
  -- chosen: cover = "event" on a random road, "road" on a bump
  local ev = simulate(t, rr, { speed = 72, record = false, cover = "event" })
  check(ev.warmup == 0 and ev.cover == "event", "cover = event")
  fails("simulate: the warm%-up %(2%.87%d* s%) is not shorter than the run %(1%.83%d* s = 30%.5 m%) "
        .. "%(the default warm%-up: the rear%-most tyre 2 s on the road%): set a shorter 'warmup', a longer 'duration' "
        .. "or 'distance' %(or road%), or cover = \"event\"", simulate, t, b, { speed = 60, cover = "road" })
  fails("simulate: option 'record' must be a boolean %(got string%) or a table {every = s}", simulate, t, b, { speed = 60, record = "x" })
  fails("simulate: option 'cover' must be 'auto', 'road' or 'event' %(got 'last'%)", simulate, t, b, { speed = 60, cover = "last" })
end)

test("a thinned record: every k-th sample, the statistics unchanged", function()
  local t, r = truck.new(), road.iso8608 { class = "C", length = 150, seed = 4 }
  local full = simulate(t, r, { speed = 60 })
  local thin = simulate(t, r, { speed = 60, record = { every = 0.01 } })
  check(thin.recorded == math.floor((full.recorded - 1) / 10) + 1, "%d rows of %d", thin.recorded, full.recorded)
  check(thin.record_every == 0.01 and full.record_every == 0.001, "record_every %s", tostring(thin.record_every))
  for _, c in ipairs { "t", "F2L", "D3R", "trailer.theta" } do
    local a, b = full:series(c), thin:series(c)
    for i = 1, #b do check(b[i] == a[10 * (i - 1) + 1], "%s row %d differs", c, i) end
  end
  for a = 1, 5 do check(thin.axles[a].dlc == full.axles[a].dlc and thin.axles[a].kdmin == full.axles[a].kdmin, "axle %d", a) end
  local long = simulate(t, nil, { speed = 60, duration = 60 })
  local lthin = simulate(t, nil, { speed = 60, duration = 60, record = { every = 0.01 } })
  check(lthin.record_bytes * 4 < long.record_bytes, "memory %d vs %d", lthin.record_bytes, long.record_bytes)
  fails("simulate: option 'record.every' must be a multiple of out_dt %(0.001 s%) %(got 0.0015%)", simulate, t, r,
    { speed = 60, record = { every = 0.0015 } })
  fails("simulate: option 'record.every' must be > 0 s", simulate, t, r, { speed = 60, record = { every = -1 } })
  fails("simulate: option 'record': unknown option 'evry'", simulate, t, r, { speed = 60, record = { evry = 0.01 } })
  fails("simulate: option 'record' as a table needs 'every'", simulate, t, r, { speed = 60, record = {} })
end)

test("acceleration points: the record's A<point> is the second derivative of the point's motion", function()
  -- without friction, whose smoothing (vmu) makes the accelerations change
  -- within a millisecond, beyond what a central difference follows
  local t = truck.new { mu1 = 0, mu2 = 0, mu3 = 0 }
  local r = road.iso8608 { class = "C", length = 120, seed = 2 }
  local res = simulate(t, r, { speed = 50, points = { "seat", { name = "rearleft", body = "trailer", x = 14, y = 1.2 } } })
  check(res.points[1].name == "seat" and res.points[1].body == "tractor" and res.points[1].x == 0 and res.points[1].y == 0,
    "the seat: the tractor over the front axle")
  local cols = res:columns()
  check(cols[#cols - 1] == "Aseat" and cols[#cols] == "Arearleft", "columns %s", table.concat(cols, " "))
  -- w = z + (X_B - x) theta + y phi; its central second difference against A
  local desc = t:describe()
  local XB
  for _, b in ipairs(desc.bodies) do if b.name == "trailer" then XB = b.x end end
  local z, th, ph, A = res:series("trailer.z"), res:series("trailer.theta"), res:series("trailer.phi"), res:series("Arearleft")
  local dt, worst, scale = res.out_dt, 0, 0
  local function w(i) return z[i] + (XB - 14) * th[i] + 1.2 * ph[i] end
  for i = 2, #A - 1 do
    local fd = (w(i + 1) - 2 * w(i) + w(i - 1)) / dt ^ 2
    worst = math.max(worst, math.abs(fd - A[i]))
    scale = math.max(scale, math.abs(A[i]))
  end
  check(scale > 0.5 and worst < 0.002 * scale, "A differs from d2w/dt2 by %g (largest |A| %g)", worst, scale)
  -- rms and peak are those of the column
  local s2, pk = 0, 0
  for _, a in ipairs(A) do s2 = s2 + a * a; pk = math.max(pk, math.abs(a)) end
  near(res.points[2].rms, math.sqrt(s2 / #A), 1e-9, 0, "rms")
  check(res.points[2].peak == pk, "peak")
  -- errors name the point
  fails("simulate: option 'points'%[1%] %('p'%): no body 'trctor' %(bodies: tractor, trailer", simulate, t, r,
    { speed = 50, points = { { name = "p", body = "trctor" } } })
  fails("simulate: option 'points'%[2%]: the name 'seat' is taken by point 1", simulate, t, r, { speed = 50, points = { "seat", "seat" } })
  fails("simulate: option 'points'%[1%] must be \"seat\" or", simulate, t, r, { speed = 50, points = { "driver" } })
  fails("simulate: option 'points'%[1%]: unknown option 'z'", simulate, t, r, { speed = 50, points = { { name = "p", z = 1 } } })
  fails("simulate: option 'points'%[1%] needs a name", simulate, t, r, { speed = 50, points = { { body = "tractor" } } })
  -- with record = false the comfort figures are there all the same
  local nr = simulate(t, r, { speed = 50, record = false, points = { "seat" } })
  check(nr.points[1].aw == res.points[1].aw, "record = false changes aw")
end)

test("ride comfort: aw of a steady sine is the ISO 2631-1 table's Wk times its r.m.s.", function()
  -- the quarter truck on a sine road: the body moves at f = v / wavelength;
  -- Wk from ISO 2631-1 Table 3 (not from vrsh's formula)
  local q = truck.new("quarter")
  for _, c in ipairs { { f = 1, wk = 0.482 }, { f = 4, wk = 0.967 }, { f = 8, wk = 1.036 } } do
    local v = 10                                              -- m/s
    local rd = sine_road(800, v / c.f, 0.002)
    local res = simulate(q, rd, { speed = 36, warmup = 10, cover = "road", record = false, points = { "seat" } })
    local p = res.points[1]
    near(p.aw / p.rms, c.wk, 0.01, 0, string.format("aw / rms at %g Hz", c.f))
    -- vdv of a sine: aw (1.5 T)^(1/4)
    near(p.vdv, p.aw * (1.5 * res.samples * res.out_dt) ^ 0.25, 0.01, 0, "vdv at " .. c.f .. " Hz")
  end
end)

test("a record worth noticing is announced before the run", function()
  local path = tmpname(".err")
  local cmd = string.format("%s -q -e 'r = simulate(truck.new(), nil, {speed = 72, duration = 1100}) print(r.record_bytes)' 2> %s",
    os.getenv("VRSH") or "./vrsh", path)
  local out = io.popen(cmd):read("a")
  local err = assert(io.open(path)):read("a")
  check(err:find("simulate: the record will hold 27%d%.?%d* MB %(1097 s of 31 columns every 0%.001 s%); record = false or "
    .. "record = {every = ...} keeps less"), "no warning: %s", err)
  check(tonumber(out) > 256e6, "record_bytes %s", out)
  local quiet = io.popen(string.format("%s -q -e 'simulate(truck.new(), nil, {speed = 72, duration = 100})' 2>&1",
    os.getenv("VRSH") or "./vrsh")):read("a")
  check(quiet == "", "a small record warned: %s", quiet)
end)

test("res:psd: a recorded column's spectrum in Hz, its integral the variance", function()
  local q = truck.new("quarter")
  local res = simulate(q, sine_road(400, 10 / 3, 0.003), { speed = 36, warmup = 5, cover = "road", points = { "seat" } })
  local p = res:psd("F1")
  check(p.column == "F1" and p.unit == "N^2/Hz" and p.segment > 1, "fields %s %s %s", p.column, p.unit, p.segment)
  -- the peak at the excitation: 10 m/s over a 3.33 m wavelength = 3 Hz
  local kmax = 1
  for k = 2, #p.G do if p.G[k] > p.G[kmax] then kmax = k end end
  local df = p.f[2] - p.f[1]
  check(math.abs(p.f[kmax] - 3) <= df, "peak at %g Hz, not 3 Hz", p.f[kmax])
  near(df, 1 / p.segment, 1e-12, 0, "resolution 1/segment")
  -- Parseval: sum G df is the variance of the samples
  local F, m, v, s = res:series("F1"), 0, 0, 0
  for _, x in ipairs(F) do m = m + x end
  m = m / #F
  for _, x in ipairs(F) do v = v + (x - m) ^ 2 end
  for _, g in ipairs(p.G) do s = s + g * df end
  near(s, v / #F, 0.01, 0, "sum G df")
  -- the unit follows the column
  check(res:psd("body.z").unit == "m^2/Hz" and res:psd("Aseat").unit == "(m/s^2)^2/Hz", "units")
  local pr = simulate(truck.new(), road.iso8608 { length = 60 }, { speed = 60 })
  check(pr:psd("D2L").unit == "m^2/Hz" and pr:psd("trailer.theta").unit == "rad^2/Hz", "units of the paper's truck")
  local p2 = res:psd("F1", { segment = 2, overlap = 0, window = "rect" })
  near(p2.segment, 2, 1e-12, 0, "segment option")
  fails("result:psd: column 't' is the time itself", res.psd, res, "t")
  fails("result:psd: unknown column 'F2L'", res.psd, res, "F2L")
  fails("result:psd: unknown option 'segmnt' %(did you mean segment", res.psd, res, "F1", { segmnt = 1 })
  fails("result:psd: option 'segment' must be between 16 samples", res.psd, res, "F1", { segment = 1e9 })
  fails("result:psd: option 'window' must be 'hann', 'hamming' or 'rect' %(got 'box'%)", res.psd, res, "F1", { window = "box" })
  fails("result:psd: option 'overlap' must be in %[0, 1%) %(got 1%)", res.psd, res, "F1", { overlap = 1 })
  fails("result:psd: option 'overlap' must be a number %(got string%)", res.psd, res, "F1", { overlap = "half" })
  fails("result:psd: nothing was recorded", function()
    local nr = simulate(q, sine_road(100, 3, 0.003), { speed = 36, record = false })
    return nr:psd("F1")
  end)
end)

test("every library vehicle and a built one: the seat, comfort, spectra and an event's cover", function()
  local bump = road.bump { height = 0.03, length = 0.5 }
  local rr = road.iso8608 { class = "C", length = 150, seed = 6 }
  local built = truck.build {
    bodies = { { name = "slab", mass = 2000, Iy = 2000, x = 1 } },
    tyres = { { name = "f", body = "slab", x = 0, y = 0, track = "left", k = 1e6, c = 1e3 },
              { name = "r", body = "slab", x = 2, y = 0, track = "left", k = 1e6, c = 1e3 } },
  }
  local list = { built }
  for _, v in ipairs(truck.library()) do list[#list + 1] = truck.new(v.name) end
  for _, t in ipairs(list) do
    local d = t:describe()
    local name = d.name or "built"
    local res = simulate(t, rr, { speed = 60, points = { "seat" } })
    local p = res.points[1]
    -- the seat is on a body no tyre stands on (the sprung one), unless there is none
    local tyre_body = {}
    for _, y in ipairs(d.tyres) do tyre_body[y.body] = true end
    local sprung = false
    for _, b in ipairs(d.bodies) do if not tyre_body[b.name] then sprung = true end end
    check(not sprung or not tyre_body[p.body], "%s: the seat is on %s, which stands on a tyre", name, p.body)
    check(p.aw > 0 and p.aw < p.rms * 1.1 and p.peak > p.rms, "%s: aw %g rms %g peak %g", name, p.aw, p.rms, p.peak)
    local ps = res:psd("F" .. res.wheels[1].name)
    check(#ps.f > 10 and ps.G[1] >= 0, "%s: psd", name)
    local ev = simulate(t, bump, { speed = 50, record = false })
    check(ev.cover == "event", "%s: cover %s", name, ev.cover)
    for a = 1, #ev.axles do
      check(ev.axles[a].kdmax_peak > 1.05, "%s: axle %d missed the bump (peak %g)", name, a, ev.axles[a].kdmax_peak)
    end
  end
end)
