-- test_road_iri.lua — IRI by segment, MRI and HRI (issue 14): the segments
-- of one continuous run add up to the whole road by the documented
-- convention, a profile built of segments of known roughness gives each
-- segment's value, the half car on identical and opposite tracks, the
-- segment table in report.csv and plot.iri.

-- the Golden Car's steady IRI on a sine of amplitude a and wavelength lam
-- (closed form, as in test_road.lua), m/km
local function sine_iri(a, lam)
  local k1, k2, c, mu, v = 653, 63.3, 6.0, 0.15, 80 / 3.6
  local function cdiv(ar, ai, br, bi) local d = br * br + bi * bi; return (ar * br + ai * bi) / d, (ai * br - ar * bi) / d end
  local function cmul(ar, ai, br, bi) return ar * br - ai * bi, ar * bi + ai * br end
  local w = 2 * math.pi * v / lam
  local Tr, Ti = cdiv(k2, w * c, k2 - w * w, w * c)
  local pr, pi_ = cmul(k2, w * c, 1 - Tr, -Ti)
  local Zr, Zi = cdiv(k1, 0, -mu * w * w + k1 + pr, pi_)
  local Hr, Hi = cmul(Tr - 1, Ti, Zr, Zi)
  local u = math.pi * 0.25 / lam
  return 1000 * math.sqrt(Hr * Hr + Hi * Hi) * a * 2 * math.pi / lam * math.abs(math.sin(u) / u) * 2 / math.pi
end

-- slope samples per segment by the documented convention: sample i (window
-- [x_i, x_i + b]) belongs to the segment holding x_i + b/2
local function counts(n, dx, seg, nseg)
  local base = dx < 0.25 and math.floor(0.25 / dx + 0.5) or 1
  local c = {}
  for k = 1, nseg do c[k] = 0 end
  for i = 0, n - 1 - base do
    local k = math.floor((i + base / 2) * dx / seg) + 1
    if k > nseg then k = nseg end
    c[k] = c[k] + 1
  end
  return c
end

test("segments of one run add up to the whole-road IRI (left, right, HRI), by the documented convention", function()
  for _, case in ipairs{ { dx = 0.05, len = 1000, seg = 100 }, { dx = 0.05, len = 1000, seg = "0.1mi" },
                         { dx = 0.3, len = 600, seg = 50 }, { dx = 0.1, len = 500.05, seg = 100 } } do
    local r = road.iso8608{class = "C", length = case.len, dx = case.dx, seed = 7, band = case.dx > 0.17 and {0.011, 1.5} or nil}
    local rows = r:iri{segment = case.seg}
    local whole = r:iri()
    local seg = type(case.seg) == "number" and case.seg or 0.1 * 1609.344
    local want_n = math.ceil(r:length() / seg * (1 - 1e-12))
    local c = counts(#r, r:info().dx, seg, want_n)
    while c[#c] == 0 do c[#c] = nil end          -- an empty last piece joins the one before
    check(#rows == #c, "%s m every %g: %d segments, want %d", tostring(case.seg), case.dx, #rows, #c)
    near(rows[#rows].to, r:length(), 0, 1e-9, "the last segment ends at the road's end")
    for _, side in ipairs{ "left", "right", "hri" } do
      local s, n = 0, 0
      for k, row in ipairs(rows) do s = s + row[side] * c[k]; n = n + c[k] end
      near(s / n, whole[side], 1e-12, 0, string.format("%s, %s m segments: weighted sum", side, tostring(case.seg)))
    end
    for k, row in ipairs(rows) do
      near(row.from, (k - 1) * seg, 1e-15, 1e-9, "from")
      check(row.mean == 0.5 * (row.left + row.right), "mean is the MRI")
      check(row.hri <= row.mean + 1e-12, "HRI %g > MRI %g", row.hri, row.mean)
    end
    check(whole.mean == 0.5 * (whole.left + whole.right), "whole-road mean")
  end
  -- a last piece that holds no slope sample: 100.1 m at dx 0.5 in 50 m segments
  local x, h = {}, {}
  for i = 0, 200 do x[i + 1] = i * 0.5; h[i + 1] = 0.003 * math.sin(i * 0.5) end
  x[#x + 1] = 100.1; h[#h + 1] = h[#h]
  local r = road.profile{x = x, h = h}
  local rows = r:iri{segment = 50}
  check(#rows == 2 or #rows == 3, "%d segments", #rows)
  near(rows[#rows].to, r:length(), 0, 1e-9, "joined to the end")
end)

test("a profile built of segments of known roughness gives each segment's value", function()
  -- four 250 m segments of a 4 m sine, amplitudes 1, 3, 0.5, 2 mm; the
  -- amplitude changes at a zero crossing; the car's memory (a few metres)
  -- blurs each boundary
  local amp, lam, dx, len = { 0.001, 0.003, 0.0005, 0.002 }, 4.0, 0.02, 250
  local x, l, r = {}, {}, {}
  for i = 0, math.floor(4 * len / dx + 0.5) do
    local xi = i * dx
    local k = math.min(4, math.floor(xi / len) + 1)
    x[#x + 1] = xi
    l[#l + 1] = amp[k] * math.sin(2 * math.pi * xi / lam)
    r[#r + 1] = amp[5 - k] * math.sin(2 * math.pi * xi / lam)
  end
  local rd = road.profile{x = x, left = l, right = r}
  local rows = rd:iri{segment = len}
  check(#rows == 4, "%d segments", #rows)
  for k = 1, 4 do
    near(rows[k].left, sine_iri(amp[k], lam), 0.02, 0, "segment " .. k .. " left")
    near(rows[k].right, sine_iri(amp[5 - k], lam), 0.02, 0, "segment " .. k .. " right")
    -- the half car sees the mean of two sines in phase
    near(rows[k].hri, sine_iri(0.5 * (amp[k] + amp[5 - k]), lam), 0.02, 0, "segment " .. k .. " HRI")
  end
  -- shorter segments resolve the boundary: the 50 m after it hold the new value
  local fine = rd:iri{segment = 50}
  near(fine[7].left, sine_iri(amp[2], lam), 0.02, 0, "50 m segment 7 (in the second 250 m)")
  near(fine[5].left, sine_iri(amp[1], lam), 0.02, 0, "50 m segment 5 (before the boundary)")
end)

test("HRI on identical and on opposite tracks; MRI", function()
  local g = road.iso8608{class = "D", length = 300, seed = 3, tracks = "identical"}
  local w = g:iri()
  check(w.left == w.right and w.hri == w.left and w.mean == w.left, "identical tracks: %g %g %g %g", w.left, w.right, w.hri, w.mean)
  local x, l, r = g:samples()
  for i = 1, #r do r[i] = -l[i] end
  local o = road.profile{x = x, left = l, right = r}:iri()
  check(o.hri == 0 and o.left > 1, "opposite tracks: HRI %g (left %g)", o.hri, o.left)
  local rows = road.profile{x = x, left = l, right = r}:iri{segment = 100}
  for _, row in ipairs(rows) do check(row.hri == 0, "segment HRI %g", row.hri) end
end)

test("the segment table in report.csv and report.print; the option's errors", function()
  local r = road.iso8608{class = "B", length = 400, seed = 2}
  local rows = r:iri{segment = 100}
  local csv = report.csv(rows)
  local head, first = csv:match("^([^\n]*)\n([^\n]*)\n")
  check(head == "from,to,left,right,mean,hri", "header %s", head)
  local v = {}
  for c in first:gmatch("[^,]+") do v[#v + 1] = tonumber(c) end
  check(v[1] == 0 and v[2] == 100 and v[3] == rows[1].left and v[6] == rows[1].hri, "row 1: %s", first)
  local p = tmpname(".csv")
  check(report.csv(rows, p) == p, "written")
  local f = io.open(p); local txt = f:read("a"); f:close()
  check(txt == csv, "the file holds the same text")
  check(report.table(rows):find("^from%s+to%s+left%s+right%s+mean%s+hri\n"), "report.table columns")
  near(r:iri{segment = "0.1 km"}[1].left, rows[1].left, 0, 0, "'0.1 km' is 100 m")
  near(r:iri{segment = "328.083989501312ft"}[1].to, 100, 1e-12, 0, "feet")
  fails("road:iri: the segment must be at least 0.25 m %(the larger of dx and the slope base; got 0.1%)", r.iri, r, {segment = 0.1})
  fails("road:iri: option 'segment' must be > 0 m %(got %-5%)", r.iri, r, {segment = -5})
  fails("road:iri: option 'segment' must be metres or a length with its unit like '0.1mi', '100m', '1km', '528ft' %(got '1 chain'%)",
        r.iri, r, {segment = "1 chain"})
  fails("road:iri: unknown option 'segmnt' %(did you mean 'segment'%?%)", r.iri, r, {segmnt = 100})
  fails("road:iri: more than 1000000 segments of 0.5 m", road.flat{length = 6e5, dx = 0.5}.iri, road.flat{length = 6e5, dx = 0.5}, {segment = 0.5})
  fails("road:iri: IRI needs at least 11 m", road.flat{length = 5}.iri, road.flat{length = 5}, {segment = 1})
end)

test("plot.iri: both tracks by segment with the whole-road values", function()
  local r = road.iso8608{class = "C", length = 500, seed = 9}
  fails("plot.iri: argument 1 must be a road %(got table%)", plot.iri, {})
  fails("plot.iri: unknown option 'segmnt' %(did you mean 'segment'%?%)", plot.iri, r, {segmnt = 100})
  fails("plot.iri: the segment must be at least 0.25 m", plot.iri, r, {segment = 0.01})
  if not os.execute("command -v gnuplot >/dev/null 2>&1") then print("# no gnuplot: skipped"); return end
  local p = tmpname(".svg")
  check(plot.iri(r, {segment = 50, file = p}) == p, "file name returned")
  local f = io.open(p); local svg = f:read("a"); f:close()
  check(svg:find("</svg>%s*$") and svg:find("left, whole road", 1, true) and svg:find("IRI (m/km)", 1, true), "svg content")
  local txt = plot.iri(r, {segment = "0.1mi", print = false})
  check(type(txt) == "string" and txt:find("distance %(m%)"), "text plot")
end)
