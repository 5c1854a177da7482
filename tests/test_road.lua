-- test_road.lua — the road binding: constructors, options and their errors,
-- the shapes of psd/classify/iri/stats, load/save, + and slice, tostring.

test("iso8608 defaults and reproducibility", function()
  local r = road.iso8608{}
  local st = r:stats()
  near(st.length, 1000, 0, 1e-9, "length")
  near(st.dx, 0.05, 0, 1e-15, "dx")
  check(st.n == 20001, "n = %d", st.n)
  local a = road.iso8608{class = "D", seed = 5, length = 300}
  local b = road.iso8608{class = "D", seed = 5, length = 300}
  local c = road.iso8608{class = "D", seed = 6, length = 300}
  local ha = select(1, a:eval(123.4)); local hb = select(1, b:eval(123.4)); local hc = select(1, c:eval(123.4))
  check(ha == hb and ha ~= hc, "seeds: %g %g %g", ha, hb, hc)
  local info = a:info()
  check(info.class == "D" and math.abs(info.Gd0 - 1024e-6) < 1e-15 and info.w == 2, "info %s", tostring(info.class))
end)

test("iso8608 variance against the closed form (class C, 20 km)", function()
  local r = road.iso8608{class = "C", length = 20000, dx = 0.1, seed = 3}
  local st = r:stats()
  local sigma = math.sqrt(256e-6 * 0.1^2 * (1 / 0.011 - 1 / 2.83))
  near(st.left.rms, sigma, 0.03, 0, "left rms")
  near(st.right.rms, sigma, 0.03, 0, "right rms")
end)

test("iso8608 option errors", function()
  fails("road.iso8608: unknown option 'lenght' %(did you mean 'length'%?%)", road.iso8608, {lenght = 5})
  fails("road.iso8608: option 'class' must be one of 'A' .. 'H' %(got Z%)", road.iso8608, {class = "Z"})
  fails("road.iso8608: option 'dx' must be > 0 and <= 10 m %(got %-1%)", road.iso8608, {dx = -1})
  fails("Nyquist", road.iso8608, {dx = 0.5})
  fails("road.iso8608: option 'tracks' must be 'independent', 'identical', 'isotropic' or 'ammon' %(got 'isotropc'; did you mean 'isotropic'%?%)",
        road.iso8608, {tracks = "isotropc"})
  fails("option 'seed' must be an integer", road.iso8608, {seed = 1.5})
  fails("option 'band' must be {nmin, nmax}", road.iso8608, {band = {1}})
  fails("option 'ammon' needs tracks = 'ammon'", road.iso8608, {ammon = {p = 2}})
  fails("unknown option 'q'", road.iso8608, {tracks = "ammon", ammon = {q = 2}})
end)

test("coherence of the isotropic model (Lua view)", function()
  local r = road.iso8608{length = 50000, dx = 0.1, tracks = "isotropic", seed = 4}
  local c = r:coherence{segment = 204.8, bands = 3}
  check(#c.n > 10 and #c.n == #c.coh2, "coherence arrays")
  -- target at the band centre: (2 pi n B K1(2 pi n B))^2 is steep; compare
  -- only where it is slowly varying, loosely (the C test is the tight one)
  for i, n in ipairs(c.n) do
    if n > 2.83 then break end
    check(c.coh2[i] >= -1e-12 and c.coh2[i] <= 1 + 1e-12, "coh2 out of [0, 1]")
    if n > 0.5 then check(c.coh2[i] < 0.05, "coh2 %g at %g cycle/m", c.coh2[i], n) end
  end
  -- what only the isotropic model gives: tracks that move together at long
  -- wavelengths (independent tracks give coh2 about 0.01 there, so this fails
  -- with the feature off)
  local low = 0
  for i, n in ipairs(c.n) do
    if n < 0.02 then low = low + 1; check(c.coh2[i] > 0.5, "isotropic coh2 %g at %g cycle/m", c.coh2[i], n) end
  end
  check(low >= 2, "bands below 0.02 cycle/m: %d", low)
  local ind = road.iso8608{length = 50000, dx = 0.1, tracks = "independent", seed = 4}:coherence{segment = 204.8, bands = 3}
  for i, n in ipairs(ind.n) do
    if n < 0.02 then check(ind.coh2[i] < 0.1, "independent coh2 %g at %g cycle/m", ind.coh2[i], n) end
  end
  local id = road.iso8608{length = 2000, tracks = "identical"}
  local ci = id:coherence{bands = 3}
  near(ci.coh2[5], 1, 1e-9, 0, "identical tracks")
end)

test("psd, classify, iri and stats shapes", function()
  local r = road.iso8608{class = "E", length = 3000, seed = 8}
  local p = r:psd{track = "right"}
  check(type(p.n) == "table" and #p.n == #p.Gd and #p.n > 100, "psd arrays")
  check(p.track == "right" and p.segment > 0, "psd fields")
  local pb = r:psd{track = "both", bands = 3, window = "hamming", overlap = 0.25, segment = 200}
  check(#pb.n < 40 and #pb.n > 10, "third-octave bands: %d", #pb.n)
  local c = r:classify()
  check(c.class == "E" and c.left.class == "E" and c.right.class == "E", "class %s", c.class)
  near(c.w, 2, 0, 0.15, "w")
  local i = r:iri()
  check(i.left > 0 and i.right > 0, "iri")
  local flat = road.flat{length = 100}
  local fi = flat:iri()
  check(fi.left == 0 and fi.right == 0, "flat IRI %g", fi.left)
  local st = r:stats()
  check(st.left.min < 0 and st.left.max > 0 and st.left.rms > 0, "stats")
  fails("road:psd: option 'window' must be 'hann', 'hamming' or 'rect'", r.psd, r, {window = "box"})
  fails("road:psd: unknown option 'segmnt' %(did you mean 'segment'%?%)", r.psd, r, {segmnt = 3})
  fails("road:psd: option 'bands' must be a whole number of bands per octave %(got 2.5%)", r.psd, r, {bands = 2.5})
  fails("road:coherence: option 'bands' must be a whole number", r.coherence, r, {bands = 0.5})
  fails("road:iri: IRI needs at least 11 m", road.flat{length = 5}.iri, road.flat{length = 5})
  local short = road.iso8608{length = 1.5, taper = 0}
  fails("road:classify: the road is too short to classify", short.classify, short)
  fails("road:classify: the road has no power in 0.011 .. 2.83 cycle/m %(a flat road%?%)", flat.classify, flat)
  fails("road:classify: the road is too short to classify %(5 m resolves 4 third%-octave bands", road.flat{length = 5}.classify, road.flat{length = 5})
end)

test("IRI of a sine against the Golden Car response", function()
  -- closed form computed here in Lua with complex arithmetic by hand
  local k1, k2, c, mu, v = 653, 63.3, 6.0, 0.15, 80 / 3.6
  local function cdiv(ar, ai, br, bi) local d = br * br + bi * bi; return (ar * br + ai * bi) / d, (ai * br - ar * bi) / d end
  local function cmul(ar, ai, br, bi) return ar * br - ai * bi, ar * bi + ai * br end
  local lam, a, dx = 4.0, 0.003, 0.02
  local w = 2 * math.pi * v / lam
  local Tr, Ti = cdiv(k2, w * c, k2 - w * w, w * c)                 -- Zs/Zu
  local pr, pi_ = cmul(k2, w * c, 1 - Tr, -Ti)                      -- (jwc + k2)(1 - T)
  local Zr, Zi = cdiv(k1, 0, -mu * w * w + k1 + pr, pi_)
  local Hr, Hi = cmul(Tr - 1, Ti, Zr, Zi)
  local gain = math.sqrt(Hr * Hr + Hi * Hi)
  local u = math.pi * 0.25 / lam
  local want = 1000 * gain * a * 2 * math.pi / lam * math.abs(math.sin(u) / u) * 2 / math.pi
  local x, h = {}, {}
  for i = 0, 100000 do x[i + 1] = i * dx; h[i + 1] = a * math.sin(2 * math.pi * i * dx / lam) end
  local iri = road.profile{x = x, h = h}:iri()
  near(iri.left, want, 0.01, 0, "IRI")
  near(iri.right, want, 0.01, 0, "IRI right")
end)

test("profile, flat and their errors", function()
  local p = road.profile{x = {0, 1, 2, 3}, left = {1, 2, 3, 4}, right = {0, 0, 1, 0}}
  local hl, hr = p:eval(2)
  check(hl == 2 and hr == 1, "eval at a sample: %g %g", hl, hr)
  check(#p == 4 and p:length() == 3, "len")
  local x, l, r = p:samples()
  check(#x == 4 and x[4] == 3 and l[1] == 0 and r[3] == 1, "samples")
  fails("road.profile: option 'x' %(positions, m%) is required", road.profile, {h = {1, 2}})
  fails("road.profile: 'x', 'left' and 'right' must have the same length %(got 3, 2, 2%)", road.profile, {x = {0, 1, 2}, h = {1, 2}})
  fails("road.profile: x%[3%] must be a number %(got string%)", road.profile, {x = {0, 1, "a"}, h = {1, 2, 3}})
  fails("road.profile: x%[3%]: x is not increasing %(0.5 after 1%)", road.profile, {x = {0, 1, 0.5}, h = {1, 2, 3}})
  fails("road.profile: give either 'h' or 'left' and 'right', not both", road.profile, {x = {0, 1}, h = {1, 2}, left = {1, 2}})
  fails("road.flat: option 'length' must be > 0 and <= 1e%+07 m %(got %-3%)", road.flat, {length = -3})
  -- a device is refused up front: /dev/zero is one endless line (the reader grew it until OOM)
  fails("road.load: /dev/zero: not a regular file", road.load, "/dev/zero")
  -- numbers are numbers, not numeric strings (as in simulate and truck.new)
  fails("road.flat: option 'length' must be a number %(got string%)", road.flat, {length = "100"})
  fails("road.profile: x%[2%] must be a number %(got string%)", road.profile, {x = {0, "1"}, h = {0, 1}})
  fails("road.iso8608: option 'band' must be {nmin, nmax} in cycle/m %(numbers%)", road.iso8608, {band = {"0.1", 1}})
  -- arrays are read raw: a lying __len (2^61 once wrapped the buffer size to 0 bytes) is not the length
  local lying = setmetatable({0, 1, 2}, { __len = function() return 2^61 end })
  local pl = road.profile{x = lying, h = {0, 0.5, 1}}
  check(#pl == 3 and pl:length() == 2, "profile from a table with __len: %d samples", #pl)
  -- a road cannot be closed early (workers of a batch may be reading it): only the GC frees it
  local ok, err = pcall(load("local r <close> = road.flat{length = 20}"))
  check(not ok and tostring(err):find("non%-closable value"), "road <close>: %s", tostring(err))
  -- freed by hand through its metatable: every user says so by name
  local gone = road.flat{length = 20}
  getmetatable(gone).__gc(gone)
  check(tostring(gone) == "road (freed)", "tostring of a freed road: %s", tostring(gone))
  fails("bad argument #2 to 'simulate' %(road has been freed%)", simulate, truck.new(), gone, {speed = 50})
  fails("simulate_batch: job 1: 'road' has been freed", simulate_batch, {{truck = truck.new(), road = gone, speed = 50}})
  -- ... but not while a batch's worker threads read it: the call by hand from the progress callback frees nothing
  local t, rd = truck.new(), road.iso8608{class = "C", length = 200, seed = 3}
  local want = simulate(t, rd, {speed = 45, record = false}).axles[2].dlc
  local jobs = {}
  for i = 1, 8 do jobs[i] = {truck = t, road = rd, speed = 40 + 5 * i, record = false} end
  local calls = 0
  local got = simulate_batch(jobs, {workers = 2, progress = function() calls = calls + 1; getmetatable(rd).__gc(rd) end})
  check(calls > 0 and got[1].axles[2].dlc == want, "batch under a hostile __gc: %d calls, dlc %g vs %g", calls, got[1].axles[2].dlc, want)
  check(rd:length() == 200, "the road survives the batch")
  -- options are read raw, as they are checked (lua_next): an __index is never asked (it could free
  -- the road meanwhile), so an option it would supply is not there
  local rd2, asked = road.flat{length = 50}, 0
  local mt = {__index = function(_, k) asked = asked + 1; getmetatable(rd2).__gc(rd2); return k == "speed" and 50 or nil end}
  fails("simulate: option 'speed' %(km/h%) is required", simulate, t, rd2, setmetatable({}, mt))
  check(simulate(t, rd2, setmetatable({speed = 50, record = false}, mt)).samples > 0, "simulate with a proxy's own fields")
  fails("road:psd: option 'segment' must be", rd2.psd, rd2, setmetatable({segment = -1}, mt))
  check(asked == 0 and rd2:length() == 50, "__index asked %d times", asked)
  -- no argument, nil and {} all mean the documented defaults: 1000 m at 0.05 m
  for _, f in ipairs{ road.flat(), road.flat(nil), road.flat{} } do
    check(f:length() == 1000 and #f == 20001, "road.flat default: %g m, %d samples", f:length(), #f)
  end
  fails("bad argument #1 to .- %(vrsh.road expected, got table%)", p.eval, {}, 1)
end)

test("bump, pothole, + and slice", function()
  local r = road.flat{length = 60}
  local b = road.bump{height = 0.05, length = 0.5, at = 20, side = "left"}
  local s = r + b
  local hl, hr = s:eval(20.25)
  near(hl, 0.05, 1e-12, 0, "bump top"); check(hr == 0, "right untouched")
  near(s:length(), 60, 0, 1e-9, "sum spans the longer road")
  local pot = road.bump{height = -0.04, length = 1, at = 5, shape = "step", side = "both", total = 10}
  local _, pr = pot:eval(5.5)
  near(pr, -0.04, 0, 1e-12, "pothole depth")
  near(pot:length(), 10, 0, 1e-9, "total")
  local ramp = road.bump{height = 0.1, length = 2, at = 1, shape = "ramp"}
  near((ramp:eval(2)), 0.05, 0, 1e-3, "ramp half way")
  near((ramp:eval(10)), 0.1, 0, 1e-12, "ramp holds")
  fails("road.bump: option 'height' %(m, negative for a pothole%) is required", road.bump, {length = 1})
  fails("road.bump: option 'shape' must be 'cosine', 'step' or 'ramp' %(got 'sine'; did you mean 'cosine'%?%)", road.bump, {height = 1, shape = "sine"})
  fails("road.bump: option 'side' must be 'left', 'right' or 'both' %(got 'up'%)", road.bump, {height = 1, side = "up"})
  fails("road.bump: 'total' must be at least", road.bump, {height = 0.1, at = 5, length = 1, total = 3})
  local g = road.iso8608{length = 200, seed = 2}
  local sl = g:slice(50, 150)
  near(sl:length(), 100, 0, 1e-9, "slice length")
  local h0 = sl:eval(0); check(h0 == 0, "slice starts at 0")
  local a1 = g:eval(100); local a0 = g:eval(50)
  near((sl:eval(50)), a1 - a0, 0, 1e-12, "slice re-based")
  fails("road:slice: need 0 <= x0 < x1 <= 200 m", g.slice, g, 10, 300)
  fails("vrsh.road expected, got number", function() return g + 1 end)
end)

test("load and save round trip, errors name file and line", function()
  local g = road.iso8608{length = 100, seed = 12}
  for _, ext in ipairs{".csv", ".erd"} do
    local p = tmpname(ext)
    check(g:save(p) == g, "save returns the road")
    local q = road.load(p)
    local x1, l1, r1 = g:samples(); local x2, l2, r2 = q:samples()
    check(#l1 == #l2, "n")
    for i = 1, #l1 do
      if l1[i] ~= l2[i] or r1[i] ~= r2[i] then error(ext .. ": sample " .. i .. " differs") end
    end
  end
  local p = tmpname(".txt")
  g:save(p, {format = "erd"})
  local f = io.open(p); local first = f:read("l"); f:close()
  check(first == "ERDFILEV2.00", "format option: %s", first)
  -- the CSV header says its units; a .crg name writes OpenCRG
  local pc = tmpname(".csv")
  g:save(pc)
  f = io.open(pc); first = f:read("l"); f:close()
  check(first == "x_m,left_m,right_m", "CSV header: %s", first)
  local pg = tmpname(".crg")
  g:save(pg)
  f = io.open(pg, "rb"); local text = f:read("a"); f:close()
  check(text:sub(1, 4) == "$CT\n" and text:find("\n#:KRBI\n", 1, true), "a .crg file is OpenCRG KRBI")
  check(#road.load(pg) == #g and road.load(pg):info().v.left == 0.9, "and reads back")
  local bad = tmpname(".csv")
  f = io.open(bad, "w"); f:write("x,left,right\n0,0,0\n0.1,0.001,zz\n"); f:close()
  fails("road.load: .-%.csv:3: column 3 is not a finite number %('zz'%)", road.load, bad)
  fails("road.load: cannot open /nonexistent/x.csv: No such file", road.load, "/nonexistent/x.csv")
  local mm = tmpname(".csv")
  f = io.open(mm, "w"); f:write("0,0\n1,5\n2,10\n"); f:close()
  near((road.load(mm, {units = "mm"}):eval(2)), 0.010, 1e-12, 0, "units mm")
  fails("road.load: option 'units' must be 'm', 'cm', 'mm', 'um', 'in' or 'ft' %(got yd%)", road.load, mm, {units = "yd"})
  fails("road:save: cannot", g.save, g, "/nonexistent/dir/x.csv")
end)

test("tostring", function()
  local s = tostring(road.iso8608{class = "B", length = 500})
  check(s:find("^road: 500 m, dx 0.05 m, class B") and s:find("RMS") and s:find("IRI"), "%s", s)
  local f = tostring(road.flat{length = 20})
  check(f:find("^road: 20 m") and not f:find("class"), "%s", f)
end)

test("tracks = function: a user squared-coherence model is realised", function()
  local seen = 0
  local r = road.iso8608{length = 50000, dx = 0.1, seed = 9, tracks = function(n) seen = seen + 1; return 0.64 end}
  check(seen > 10000, "called for every frequency of the band (%d)", seen)
  local c = r:coherence{segment = 204.8, bands = 3}
  for i, n in ipairs(c.n) do
    if n > 0.03 and n < 2.5 then near(c.coh2[i], 0.64, 0, 0.05, "coh2 at " .. n) end
  end
  -- the right track keeps the ISO power
  local sigma = math.sqrt(256e-6 * 0.1^2 * (1 / 0.011 - 1 / 2.83))
  near(r:stats().right.rms, sigma, 0.03, 0, "right rms")
  fails("road.iso8608: the 'tracks' function must return a squared coherence in %[0, 1%] %(got 2 at n = ",
        road.iso8608, {tracks = function() return 2 end})
  fails("road.iso8608: the 'tracks' function must return a squared coherence in %[0, 1%] %(got nil",
        road.iso8608, {tracks = function() end})
  fails("boom", road.iso8608, {tracks = function() error("boom") end})
end)
