-- test_simulate.lua — simulate() and results: equilibrium, static loads,
-- symmetry, RK4 order, default accuracy, lift-off and bump stops, the
-- record (series, csv), result shapes and the error messages.
local g = 9.81

-- a deterministic rough two-track profile (sums of sines), tapered over 20 m
local function rough(len, amp, dx, seed)
  dx = dx or 0.05
  local x, L, R = {}, {}, {}
  local ph = seed or 0
  for i = 0, math.floor(len / dx) do
    local s = i * dx
    local w = s < 20 and 0.5 * (1 - math.cos(math.pi * s / 20)) or 1
    x[#x + 1] = s
    L[#L + 1] = amp * w * (math.sin(2 * math.pi * s / 11.3 + ph) + 0.5 * math.sin(2 * math.pi * s / 3.7 + 2 * ph)
      + 0.25 * math.sin(2 * math.pi * s / 1.3 + 1))
    R[#R + 1] = amp * w * (math.sin(2 * math.pi * s / 9.1 + 1) + 0.5 * math.sin(2 * math.pi * s / 4.3 + ph)
      + 0.25 * math.sin(2 * math.pi * s / 1.1 + 3 * ph))
  end
  return x, L, R
end

test("at rest on a flat road the truck stays in equilibrium", function()
  local res = simulate(truck.new(), road.flat { length = 300 }, { speed = 1, duration = 10, warmup = 0, out_dt = 0.01 })
  check(res.samples == 1001 and res.recorded == 1001, "%d samples", res.samples)
  for _, c in ipairs { "tractor.z", "tractor.theta", "tractor.phi", "trailer.z", "trailer.theta", "trailer.phi", "axle1.z", "axle1.phi",
                       "bogie2.z", "bogie2.theta", "bogie2.phi", "bogie3.z", "bogie3.theta", "bogie3.phi" } do
    local s = res:series(c)
    for i = 1, #s, 10 do check(math.abs(s[i]) < 1e-9, "%s = %g at sample %d", c, s[i], i) end
    check(math.abs(s[#s]) < 1e-9, "%s = %g after 10 s", c, s[#s])
  end
  -- static axle loads from §4, independently
  local Ws, Wc = 27542 * g, 4871 * g
  local Pk = Ws * 4.862 / (5.057 + 4.862)
  local S2 = (Wc * 0.847 + Pk * (0.847 + 3.121)) / (0.847 + 3.356)
  local S1 = Wc + Pk - S2
  local want = { S1 + 584 * g, (S2 + 1554 * g) / 2, (S2 + 1554 * g) / 2, (Ws - Pk + 1314 * g) / 2, (Ws - Pk + 1314 * g) / 2 }
  local tonnes = { 5.23, 7.64, 7.64, 7.68, 7.68 }
  for a = 1, 5 do
    near(res.axles[a].Fs, want[a], 1e-12, 0, "axle Fs " .. a)
    near(res.axles[a].Fs / g / 1000, tonnes[a], 1e-3, 0, "axle t " .. a)
    near(res.axles[a].dlc, 0, 0, 1e-12); near(res.axles[a].kdmin, 1, 1e-12); near(res.axles[a].nu, 1, 1e-12)
    near(res.axles[a].kd_p05, 1, 0, 1e-3); near(res.axles[a].kd_p95, 1, 0, 1e-3)
  end
  near(res.wheels[1].Fs, want[1] / 2, 1e-12)
end)

test("result shapes", function()
  local x, L, R = rough(120, 0.005)
  local res = simulate(truck.new(), road.profile { x = x, left = L, right = R }, { speed = 54 })
  local names = { "1L", "1R", "2L", "2R", "3L", "3R", "4L", "4R", "5L", "5R" }
  check(#res.wheels == 10 and #res.axles == 5 and #res.suspension == 6, "counts")
  for i, w in ipairs(res.wheels) do
    check(w.name == names[i] and w.axle == (i + 1) // 2 and w.side == (i % 2 == 1 and "L" or "R"), "wheel %d: %s", i, w.name)
    for _, f in ipairs { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" } do
      check(type(w[f]) == "number" and w[f] == w[f], "wheel %s.%s = %s", w.name, f, tostring(w[f]))
    end
    near(w.kdmax, 1 + 1.64 * w.dlc, 1e-12); near(w.nu, 1 + 6 * w.dlc ^ 2 + 3 * w.dlc ^ 4, 1e-12)
    check(w.kdmin <= w.kd_p05 and w.kd_p05 <= 1.02 and w.kd_p95 >= 0.98 and w.kd_p95 <= w.kdmax_peak,
      "wheel %s ordering %g %g %g %g", w.name, w.kdmin, w.kd_p05, w.kd_p95, w.kdmax_peak)
  end
  for a, ax in ipairs(res.axles) do
    check(ax.axle == a and ax.name == tostring(a), "axle %d", a)
    near(ax.Fs, res.wheels[2 * a - 1].Fs + res.wheels[2 * a].Fs, 1e-12)
  end
  for k, s in ipairs(res.suspension) do
    check(s.name == names[k] and s.group == (k + 1) // 2 and s.bumpstop == 0 and s.max_compression > 0, "susp %d", k)
  end
  near(res.speed, 54, 1e-12); near(res.duration, 120 / 15, 1e-12); near(res.distance, 120, 1e-12)
  near(res.warmup, 14.548 / 15 + 2, 1e-9)
  check(res.method == "rk4" and res.dt == 1e-3 and res.out_dt == 1e-3, "method %s", res.method)
  check(res.rtol == nil and res.atol == nil, "rk4 has no tolerances: rtol %s", tostring(res.rtol))
  local ad = simulate(truck.new(), nil, { speed = 54, duration = 3, method = "rkck", rtol = 1e-5, atol = 1e-8, record = false })
  check(ad.rtol == 1e-5 and ad.atol == 1e-8 and ad.method == "rkck", "adaptive tolerances %s %s", tostring(ad.rtol), tostring(ad.atol))
  check(ad.road == nil and ad.truck.KT1 == 8.9665e5 and ad.cover == "road" and ad.record_every == nil and ad.recorded == 0,
    "a flat run: road nil, cover %s", ad.cover)
  check(res.samples == math.floor(res.duration * 1000 + 1e-6) - math.ceil(res.warmup * 1000 - 1e-6) + 1,
    "samples %d", res.samples)
  -- the statistics are those of the record
  local F, ss, mn, mx = res:series("F3R"), 0, math.huge, 0
  local Fs = res.wheels[6].Fs
  for _, v in ipairs(F) do ss = ss + (v - Fs) ^ 2; mn = math.min(mn, v); mx = math.max(mx, v) end
  near(res.wheels[6].dlc, math.sqrt(ss / #F) / Fs, 1e-10); near(res.wheels[6].kdmin, mn / Fs, 1e-12)
  near(res.wheels[6].kdmax_peak, mx / Fs, 1e-12)
  local t = res:series("t")
  near(t[1], res.t_first, 0, 1e-12); near(t[#t], res.t_last, 0, 1e-12); near(t[2] - t[1], 1e-3, 1e-9)
  check(tostring(res):find("axle +Fs/kN +DLC +kdmin +kdmax +kdmax_peak +nu +liftoff"), "tostring: %s", tostring(res))
  check(select(2, tostring(res):gsub("\n", "")) == 7, "tostring lines: %s", tostring(res))
  check(res.truck.KT1 == 8.9665e5 and getmetatable(res.road).__name == "vrsh.road", "truck/road kept")
  fails("result: unknown field 'wheel' %(did you mean wheels", function() return res.wheel end)
  fails("read%-only", function() res.speed = 3 end)
end)

test("tostring(res): the peak factor, the record's size, rare values not rounded to 0", function()
  local res = simulate(truck.new(), road.iso8608 { class = "D", length = 200, seed = 3 }, { speed = 72 })
  local text = tostring(res)
  -- each axle line: Fs DLC kdmin kdmax kdmax_peak nu liftoff, as the fields say
  for a = 1, 5 do
    local ax = res.axles[a]
    local line = text:match("\n +" .. a .. " ([^\n]+)")
    check(line, "no line for axle %d in\n%s", a, text)
    local cells = {}
    for c in line:gmatch("%S+") do cells[#cells + 1] = c end
    local want = { ax.Fs / 1000, ax.dlc, ax.kdmin, ax.kdmax, ax.kdmax_peak, ax.nu, ax.liftoff }
    for i, w in ipairs(want) do
      local c = cells[i]
      if c == "<1e-4" then check(w > 0 and w < 5e-5, "axle %d cell %d '<1e-4' for %g", a, i, w)
      else near(tonumber(c), w, 0, i == 1 and 0.005 or 5e-5, "axle " .. a .. " cell " .. i) end
    end
  end
  check(res.axles[2].kdmax_peak > res.axles[2].kdmax, "this road's peak (%g) should pass Eq. 11 (%g)",
    res.axles[2].kdmax_peak, res.axles[2].kdmax)
  local mb = tonumber(text:match("record: %d+ rows x 31 columns every 0%.001 s, ([%d.]+) MB"))
  check(mb and math.abs(mb - res.record_bytes / 1e6) < 0.01 * mb, "record size in\n%s (%d bytes)", text, res.record_bytes)
  check(res.record_bytes >= res.recorded * 31 * 8 and res.record_bytes < res.recorded * 31 * 8 + 2 ^ 21 + 1,
    "record_bytes %d for %d rows", res.record_bytes, res.recorded)
  check(tostring(simulate(truck.new(), road.iso8608 { length = 100 }, { speed = 50, record = false }))
    :find("record: none"), "no record")
end)

test("the nested tables of a result are read-only, and read like tables", function()
  local res = simulate(truck.new(), road.iso8608 { class = "C", length = 100, seed = 2 }, { speed = 60 })
  local dlc = res.axles[2].dlc
  fails("result: res%.axles%[2%] is read%-only %(tried to set 'dlc'%)", function() res.axles[2].dlc = 9 end)
  fails("result: res%.axles is read%-only %(tried to set '2'%)", function() res.axles[2] = {} end)
  fails("result: res%.wheels%[3%] is read%-only", function() res.wheels[3].name = "x" end)
  fails("result: res%.suspension is read%-only", function() table.insert(res.suspension, 1) end)
  fails("protected metatable", function() setmetatable(res.axles, nil) end)
  check(getmetatable(res.axles) == "read-only result table", "getmetatable reaches the data")
  check(res.axles[2].dlc == dlc and report.json(res):find(string.format('"dlc": %s', report.number(dlc)), 1, true),
    "the value changed or report.json does not write it")
  -- reading: #, ipairs, pairs, fields
  check(#res.axles == 5 and #res.wheels == 10 and #res.suspension == 6, "lengths")
  local n, keys = 0, 0
  for i, a in ipairs(res.axles) do n = n + 1; check(a.axle == i, "axle %d", i) end
  for _ in pairs(res.wheels[1]) do keys = keys + 1 end
  check(n == 5 and keys == 12, "ipairs %d, pairs %d keys", n, keys)
end)

test("identical tracks give no roll; swapped tracks mirror", function()
  local x, L, R = rough(100, 0.01)
  local t = truck.new()
  local same = simulate(t, road.profile { x = x, left = L, right = L }, { speed = 60 })
  for _, c in ipairs { "tractor.phi", "trailer.phi", "axle1.phi", "bogie2.phi", "bogie3.phi" } do
    for _, v in ipairs(same:series(c)) do check(v == 0, "%s = %g on identical tracks", c, v) end
  end
  local a = simulate(t, road.profile { x = x, left = L, right = R }, { speed = 60 })
  local b = simulate(t, road.profile { x = x, left = R, right = L }, { speed = 60 })
  for i = 1, 10 do
    local j = i % 2 == 1 and i + 1 or i - 1
    near(a.wheels[i].dlc, b.wheels[j].dlc, 1e-9, 0, "dlc " .. a.wheels[i].name)
    near(a.wheels[i].kdmin, b.wheels[j].kdmin, 1e-9, 0, "kdmin " .. a.wheels[i].name)
  end
  local pa, pb = a:series("trailer.phi"), b:series("trailer.phi")
  for i = 1, #pa, 50 do near(pb[i], -pa[i], 1e-9, 1e-15, "trailer.phi") end
  check(a.wheels[1].dlc ~= a.wheels[2].dlc, "tracks should differ")
end)

test("RK4: halving the step reduces the error about 16x", function()
  local x, L, R = rough(60, 0.004)
  local r = road.profile { x = x, left = L, right = R }
  local t = truck.new()
  local o = { speed = 50, distance = 58 }     -- stop short of the road end (a kink)
  local function run(extra)
    local q = {}
    for k, v in pairs(o) do q[k] = v end
    for k, v in pairs(extra) do q[k] = v end
    return simulate(t, r, q):series("F2L")
  end
  local ref = run { method = "rk8pd", rtol = 1e-11, atol = 1e-14 }
  local function err(F) local e = 0 for i = 1, #ref do e = math.max(e, math.abs(F[i] - ref[i])) end return e end
  local e1, e2, e3 = err(run { dt = 1e-3 }), err(run { dt = 5e-4 }), err(run { dt = 2.5e-4 })
  check(e1 / e2 > 11 and e1 / e2 < 22 and e2 / e3 > 11 and e2 / e3 < 22,
    "errors %.3g %.3g %.3g N: ratios %.1f %.1f", e1, e2, e3, e1 / e2, e2 / e3)
end)

test("default settings agree with a tight adaptive run within 0.5% on DLC", function()
  local t = truck.new()
  for _, case in ipairs { { "C", 90 }, { "E", 40 } } do
    local r = road.iso8608 { class = case[1], length = 150, seed = 3 }
    local def = simulate(t, r, { speed = case[2], record = false })
    local ref = simulate(t, r, { speed = case[2], record = false, method = "rk8pd", rtol = 1e-10, atol = 1e-13 })
    for i = 1, 10 do near(def.wheels[i].dlc, ref.wheels[i].dlc, 5e-3, 0, case[1] .. " dlc " .. i) end
    for a = 1, 5 do near(def.axles[a].dlc, ref.axles[a].dlc, 5e-3, 0, case[1] .. " axle dlc " .. a) end
    check(def.recorded == 0, "record = false kept %d rows", def.recorded)
  end
end)

test("a big bump: lift-off, kdmin = 0, F never < 0, bump stops", function()
  local x, L, R = {}, {}, {}
  for i = 0, 5000 do
    local s = i * 0.02
    x[#x + 1] = s
    local u = s - 40
    local h = (u > 0 and u < 1) and 0.06 * (1 - math.cos(2 * math.pi * u)) or 0
    L[#L + 1] = h; R[#R + 1] = 0.8 * h
  end
  local res = simulate(truck.new(), road.profile { x = x, left = L, right = R }, { speed = 60, warmup = 1 })
  local lifted, minF = 0, math.huge
  for i, w in ipairs(res.wheels) do
    local F, zeros = res:series("F" .. w.name), 0
    for _, v in ipairs(F) do minF = math.min(minF, v); if v == 0 then zeros = zeros + 1 end end
    near(w.liftoff, zeros / #F, 0, 1e-15, "liftoff " .. w.name)
    if w.liftoff > 0 then lifted = lifted + 1; check(w.kdmin == 0, "%s lifted, kdmin %g", w.name, w.kdmin) end
  end
  check(minF == 0, "smallest wheel force %g", minF)
  check(lifted >= 2, "%d wheels lifted", lifted)
  local stopped = 0
  for _, s in ipairs(res.suspension) do
    if s.bumpstop > 0 then stopped = stopped + 1; check(s.max_compression > s.fd, "%s", s.name) end
    local D, mx = res:series("D" .. s.name), -math.huge
    for _, v in ipairs(D) do mx = math.max(mx, v) end
    near(s.max_compression, mx, 0, 0, "max_compression " .. s.name)
  end
  check(stopped >= 1, "no stopper touched")
end)

test("friction with small vmu behaves like Coulomb friction", function()
  -- tanh(v/vmu) -> sign(v): the run converges as vmu -> 0, at first order
  -- (the gap halves with vmu), and friction matters (vs mu = 0)
  local x, L, R = rough(60, 0.004)
  local r = road.profile { x = x, left = L, right = R }
  local base = truck.new():scale { mu = 4 }
  local dlc = {}
  for k, vmu in ipairs { 2e-3, 1e-3, 5e-4 } do
    local t = base:copy()
    t.vmu = vmu
    dlc[k] = simulate(t, r, { speed = 50, dt = vmu / 40, record = false }).wheels
  end
  local free = simulate(base:scale { mu = 0 }, r, { speed = 50, record = false }).wheels
  for i = 1, 10 do
    local d1, d2 = dlc[2][i].dlc - dlc[1][i].dlc, dlc[3][i].dlc - dlc[2][i].dlc
    check(d1 / d2 > 1.5 and d1 / d2 < 3, "wheel %d: DLC steps %g, %g as vmu halves", i, d1, d2)
    check(math.abs(d2) < 0.02 * dlc[3][i].dlc, "wheel %d not converged: %g", i, d2)
    check(math.abs(dlc[3][i].dlc / free[i].dlc - 1) > 0.03, "friction has no effect on wheel %d", i)
  end
end)

test("record: series, csv (atomic), record = false", function()
  local x, L, R = rough(60, 0.004)
  local r = road.profile { x = x, left = L, right = R }
  local res = simulate(truck.new(), r, { speed = 40, out_dt = 0.01 })
  local path = tmpname(".csv")
  check(res:csv(path) == path, "csv returns the path")
  local f = assert(io.open(path))
  local header = f:read("l")
  check(header:find("^t,F1L,F1R,F2L,F2R,F3L,F3R,F4L,F4R,F5L,F5R,D1L,"), "header %s", header)
  local cols = res:columns()
  check(header == table.concat(cols, ","), "header vs columns")
  local rows, first = 0, nil
  for line in f:lines() do rows = rows + 1; first = first or line end
  f:close()
  check(rows == res.recorded and rows == res.samples, "%d rows, %d samples", rows, res.samples)
  local v = {}
  for s in first:gmatch("[^,]+") do v[#v + 1] = tonumber(s) end
  near(v[1], res:series("t")[1], 1e-14); near(v[5], res:series("F2R")[1], 1e-14)
  near(v[#v], res:series("bogie3.phi")[1], 1e-14, 1e-300)
  -- the file has the umask's mode, like any other output (road:save, report.csv), not mkstemp's 0600
  local other = tmpname(".csv")
  r:save(other)
  local function mode(p) local h = io.popen("stat -c %a '" .. p .. "'"); local m = h:read("l"); h:close(); return m end
  check(mode(path) == mode(other), "csv mode %s, road:save mode %s", mode(path), mode(other))
  local dir = path:match("^(.*)/")
  local p = io.popen("ls " .. dir .. " | grep -c '" .. path:match("[^/]+$") .. ".tmp' || true")
  check(p:read("n") == 0, "temp file left behind"); p:close()
  fails("result:series: unknown column 'F2l' %(did you mean F2L", res.series, res, "F2l")
  fails("result:csv: cannot create a file next to '/nonexistent/x.csv'", res.csv, res, "/nonexistent/x.csv")
  local nr = simulate(truck.new(), r, { speed = 40, record = false })
  check(nr.recorded == 0 and nr.samples > 0, "record = false")
  fails("result:series: nothing was recorded %(simulate with record = true%)", nr.series, nr, "F1L")
  fails("result:csv: nothing was recorded", nr.csv, nr, path)
end)

-- the windowed minima of a record-length study, done in Lua on the series
local function lua_minima(res, axles, bw)
  local F, Fs = {}, {}
  for i, a in ipairs(axles) do
    F[i] = { res:series("F" .. a .. "L"), res:series("F" .. a .. "R") }
    Fs[i] = res.axles[a].Fs
  end
  local n = #F[1][1]
  local nblocks = bw and n // bw or 0
  local blocks, whole, m, inb, nb = {}, math.huge, math.huge, 0, 0
  for k = 1, n do
    local x
    for i = 1, #axles do
      local q = (F[i][1][k] + F[i][2][k]) / Fs[i]
      if i == 1 then x = q else x = x < q and x or q end
    end
    if x < whole then whole = x end
    if nb < nblocks then
      if x < m then m = x end
      inb = inb + 1
      if inb == bw then nb = nb + 1; blocks[nb], m, inb = m, math.huge, 0 end
    end
  end
  return whole, blocks
end

test("result:axle_minima: the smallest F_a/F_Sa, whole and in blocks, as a Lua loop over the series gets it", function()
  local t = truck.new()
  for _, c in ipairs { { "C", 1, 72 }, { "E", 2, 60 } } do   -- E: wheels leave the road, minima of 0
    local res = simulate(t, road.iso8608 { class = c[1], length = 120, seed = c[2] }, { speed = c[3] })
    for _, q in ipairs { { { 2, 3 }, 250 }, { { 1 }, 7 }, { { 3, 1, 5 }, 1000 }, { { 2 }, res.recorded + 1 }, { { 4 } } } do
      local whole, blocks = res:axle_minima(q[1], q[2])
      local w, b = lua_minima(res, q[1], q[2])
      local what = string.format("class %s, axles %s, block %s", c[1], table.concat(q[1], " "), tostring(q[2]))
      check(whole == w and 1 / whole == 1 / w, "%s: whole %.17g, Lua %.17g", what, whole, w)
      check(#blocks == #b and #b == (q[2] and res.recorded // q[2] or 0), "%s: %d blocks, Lua %d", what, #blocks, #b)
      for i = 1, #b do
        check(blocks[i] == b[i] and 1 / blocks[i] == 1 / b[i], "%s: block %d %.17g, Lua %.17g", what, i, blocks[i], b[i])
      end
    end
    if c[1] == "E" then check(res:axle_minima(2) == 0, "class E: lift-off on axle 2") end
    check(res:axle_minima(3) == res:axle_minima { 3 } and res:axle_minima(3) > 0 or c[1] == "E", "a number is a list of one")
    near(res:axle_minima { 2 }, res.axles[2].kdmin, 1e-12, 1e-12, "axle 2 minimum vs kdmin")
  end
  local res = simulate(t, road.iso8608 { class = "C", length = 60, seed = 1 }, { speed = 72 })
  fails("result:axle_minima: axles%[2%] must be an axle number 1 %.%. 5 %(got 6%)", res.axle_minima, res, { 2, 6 })
  fails("result:axle_minima: axles%[1%] must be an axle number 1 %.%. 5 %(got 1.5%)", res.axle_minima, res, { 1.5 })
  fails("result:axle_minima: argument 'axles' must list 1 to %d+ axles %(got 0%)", res.axle_minima, res, {})
  fails("result:axle_minima: argument 'axles' must be an axle number or a list of them %(got string%)",
    res.axle_minima, res, "2")
  fails("result:axle_minima: argument 'block' must be an integer >= 1 rows %(got 0%)", res.axle_minima, res, 2, 0)
  fails("result:axle_minima: argument 'block' must be an integer >= 1 rows %(got 2.5%)", res.axle_minima, res, 2, 2.5)
  -- a repeated axle is refused (a list of many repeats once read past the tyres)
  fails("result:axle_minima: axles%[3%] repeats axle 2", res.axle_minima, res, { 2, 3, 2 })
  local many = {}
  for i = 1, 33 do many[i] = 2 end
  fails("result:axle_minima: argument 'axles' must list 1 to 5 axles %(got 33%)", res.axle_minima, res, many)
  fails("simulate: option 'minima.axles' must list 1 to 5 axles %(got 33%)", simulate, t, road.iso8608 { length = 60 },
    { speed = 72, minima = { axles = many } })
  -- numbers only, as everywhere: not a string that reads as one
  fails("result:axle_minima: axles%[1%] must be an axle number 1 %.%. 5 %(got string%)", res.axle_minima, res, { "2" })
  fails("result:axle_minima: argument 'block' must be an integer >= 1 rows %(got string%)", res.axle_minima, res, 2, "5")
  check(res:axle_minima(2.0) == res:axle_minima { 2 }, "2.0 is axle 2")
  local nr = simulate(t, road.iso8608 { class = "C", length = 60, seed = 1 }, { speed = 72, record = false })
  fails("result:axle_minima: nothing was recorded %(simulate with record = true%)", nr.axle_minima, nr, 2)
end)

test("option 'minima': the same minima without a record, in simulate and in a batch's lanes", function()
  local t = truck.new()
  local function same(a, b, what)
    check(a.whole == b.whole and 1 / a.whole == 1 / b.whole, "%s: whole %.17g vs %.17g", what, a.whole, b.whole)
    check(#a.blocks == #b.blocks, "%s: %d blocks vs %d", what, #a.blocks, #b.blocks)
    for i = 1, #b.blocks do
      check(a.blocks[i] == b.blocks[i] and 1 / a.blocks[i] == 1 / b.blocks[i], "%s: block %d", what, i)
    end
  end
  local jobs, want = {}, {}
  for k, c in ipairs { { "C", 1, 72, { 2, 3 }, 250 }, { "E", 2, 60, { 3, 1, 5 }, 7 }, { "D", 3, 90, 4 } } do
    local r = road.iso8608 { class = c[1], length = 150, seed = c[2] }
    local m = { axles = c[4], block = c[5] }
    local res = simulate(t, r, { speed = c[3], minima = m })      -- with the record: both from the same samples
    local w, b = res:axle_minima(c[4], c[5])
    local what = "simulate, class " .. c[1]
    same(res.minima, { whole = w, blocks = b }, what)
    check(res.minima.block == c[5] and res.minima.axles[1] == (type(c[4]) == "table" and c[4][1] or c[4]), "%s: fields", what)
    check(#res.minima.blocks == (c[5] and res.samples // c[5] or 0), "%s: full blocks only", what)
    want[k] = res.minima
    for _ = 1, 2 do jobs[#jobs + 1] = { truck = t, road = r, speed = c[3], record = false, minima = m } end
  end
  local out = simulate_batch(jobs)
  for i, res in ipairs(out) do
    check(res.recorded == 0, "batch job %d: no record", i)
    same(res.minima, want[(i + 1) // 2], "batch job " .. i)
  end
  local plain = simulate(t, road.flat { length = 60 }, { speed = 50, record = false })
  check(plain.minima == nil, "res.minima is nil without the option")
  fails("res.minima.blocks is read%-only", function() want[1].blocks[1] = 0 end)
  local r = road.flat { length = 60 }
  fails("simulate: option 'minima' must be a table {axles = {...}, block = rows} %(got number%)", simulate, t, r,
    { speed = 50, minima = 2 })
  fails("simulate: option 'minima' needs 'axles'", simulate, t, r, { speed = 50, minima = { block = 3 } })
  fails("simulate: option 'minima.axles'%[2%] must be an axle number 1 %.%. 5 %(got 9%)", simulate, t, r,
    { speed = 50, minima = { axles = { 1, 9 } } })
  fails("simulate: option 'minima.block' must be an integer >= 1 samples %(got 0%)", simulate, t, r,
    { speed = 50, minima = { axles = 2, block = 0 } })
  fails("simulate: option 'minima': unknown option 'blocks' %(did you mean block%?%)", simulate, t, r,
    { speed = 50, minima = { axles = 2, blocks = 4 } })
  fails("simulate_batch: job 2: option 'minima.axles' must be an axle number 1 %.%. 5 %(got 0%)", simulate_batch,
    { { truck = t, road = r, speed = 50 }, { truck = t, road = r, speed = 50, minima = { axles = 0 } } })
end)

test("error messages", function()
  local t, r = truck.new(), road.flat { length = 200 }
  local cases = {
    { "option 'speed' %(km/h%) is required", {} },
    { "simulate: unknown option 'sped' %(did you mean speed%?%)", { sped = 50 } },
    { "unknown option 'out_dtt' %(did you mean out_dt", { speed = 50, out_dtt = 1 } },
    { "simulate: option 'speed' must be > 0 km/h %(got %-5%)", { speed = -5 } },
    { "option 'speed' must be > 0 km/h %(got 0%)", { speed = 0 } },
    { "option 'speed' must be <= 300 km/h %(got 1000%)", { speed = 1000 } },
    { "option 'speed' must be a number %(got string%)", { speed = "fast" } },
    { "option 'dt' must be > 0 s %(got 0%)", { speed = 50, dt = 0 } },
    { "option 'dt' must be > 0 s %(got %-0.001%)", { speed = 50, dt = -1e-3 } },
    { "option 'out_dt' must be > 0 s", { speed = 50, out_dt = -1 } },
    { "option 'warmup' must be >= 0 s %(got %-1%)", { speed = 50, warmup = -1 } },
    { "option 'rtol' must be in %(0, 1%)", { speed = 50, method = "rkf45", rtol = 2 } },
    { "option 'method' must be 'rk4', 'rkf45', 'rkck' or 'rk8pd' %(got 'rk5'; did you mean 'rk4'%?%)", { speed = 50, method = "rk5" } },
    { "option 'method' must be a string %(got number%)", { speed = 50, method = 1 } },
    { "option 'record' must be a boolean %(got number%)", { speed = 50, record = 1 } },
    { "give option 'duration' or 'distance', not both", { speed = 50, duration = 3, distance = 30 } },
    { "simulate: the warm%-up %(100 s%) is not shorter than the run", { speed = 50, warmup = 100 } },
    { "simulate: the warm%-up %([%d.]+ s%) is not shorter than the run %(2 s = 27.7778 m%) %(the default warm%-up", { speed = 50, duration = 2 } },
    { "option 'speed' must be > 0 km/h %(got %-?nan%)", { speed = 0 / 0 } },
  }
  for _, c in ipairs(cases) do fails(c[1], simulate, t, r, c[2]) end
  fails("road %(10 m%) is shorter than the truck %(14.548 m", simulate, t, road.flat { length = 10 }, { speed = 50 })
  fails("simulate: a flat run needs option 'duration' or 'distance'", simulate, t, nil, { speed = 50 })
  fails("simulate: argument 3 must be the options table", simulate, t, r)
  fails("truck expected, got table", simulate, {}, r, { speed = 50 })
  local x, L, R = rough(60, 0.004)
  fails("simulate: option 'dt' must be <= 0.001778 s for rk4 with this truck %(got 0.05%): its fastest mode %(bogie2%.phi, eigenvalue %-1566.9 1/s",
    simulate, t, road.profile { x = x, left = L, right = R }, { speed = 50, dt = 0.05, out_dt = 0.05 })
  -- the limit follows the truck: halving vmu about halves it
  fails("option 'dt' must be <= 0.000918", simulate, truck.new { vmu = 0.005 }, road.profile { x = x, left = L, right = R }, { speed = 50 })
  local res = simulate(t, nil, { speed = 50, duration = 3, warmup = 1 })
  near(res.distance, 50 / 3.6 * 3, 1e-12)
end)
