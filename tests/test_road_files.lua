-- test_road_files.lua — road.load on profile files as engineers have them
-- (issue 14): ERD headers as LTPP/ProVAL write them, CSV headers with units,
-- missing-value codes, decimal commas, more columns than three or none for x,
-- reversed stationing; each from a small file written here, with the exact
-- message for every refusal; the same road in m, mm, in and ft.

local function file(text, suffix)
  local p = tmpname(suffix or ".csv")
  local f = assert(io.open(p, "wb")); f:write(text); f:close()
  return p
end

-- refuses(text, f, ...): f(...) raises an error that contains text (plain)
local function refuses(text, f, ...)
  local ok, err = pcall(f, ...)
  if ok then error("expected an error containing '" .. text .. "', but the call succeeded", 2) end
  if not tostring(err):find(text, 1, true) then error("error '" .. tostring(err) .. "' lacks '" .. text .. "'", 2) end
  return err
end

local function base(p) return p:match("[^/]+$") end

-- every sample of two roads within tol (metres)
local function same_road(a, b, tol, what)
  check(#a == #b, "%s: %d samples, want %d", what, #a, #b)
  near(a:info().dx, b:info().dx, 1e-12, 0, what .. " dx")
  local _, l1, r1 = a:samples()
  local _, l2, r2 = b:samples()
  for i = 1, #l1 do
    if math.abs(l1[i] - l2[i]) > tol or math.abs(r1[i] - r2[i]) > tol then
      error(string.format("%s: sample %d: %.17g/%.17g, want %.17g/%.17g", what, i, l1[i], r1[i], l2[i], r2[i]), 2)
    end
  end
end

-- a smooth two-track profile in metres: x, left, right (n samples every dx)
local function profile(n, dx)
  local x, l, r = {}, {}, {}
  for i = 0, n - 1 do
    x[i + 1] = i * dx
    l[i + 1] = 0.004 * math.sin(i * dx / 1.7) + 0.0015 * math.sin(i * dx * 3.1)
    r[i + 1] = 0.003 * math.cos(i * dx / 2.3) - 0.003 + 0.001 * math.sin(i * dx * 5.3)
  end
  return x, l, r
end

-- ERD --------------------------------------------------------------------------

-- the header of an LTPP profile: line 2 ends with a comma, keywords fill 8
-- columns, three sensors in mm
local function ltpp(n, dx, rows)
  local t = { "ERDFILEV2.00",
    string.format("      3,%7d,     -1,      1,      5,%13.4f,     -1,", n, dx),
    "TITLE   LTPP SPS Section 990101: Run 1", "UNITSNAMmm      mm      mm", "XUNITS  m", "DATE    11/Apr/1997", "", "END" }
  for _, r in ipairs(rows) do t[#t + 1] = string.format(" %.3f %.3f %.3f", r[1], r[2], r[3]) end
  return table.concat(t, "\n") .. "\n"
end

test("ERD: line 2 with a trailing comma, fixed-width UNITSNAM in mm, three sensors chosen with channels", function()
  local x, l, r = profile(1000, 0.025)
  local rows = {}
  for i = 1, #x do rows[i] = { 1000 * l[i], 1000 * (l[i] + r[i]) / 2, 1000 * r[i] } end
  local p = file(ltpp(#x, 0.025, rows), ".erd")
  refuses(base(p) .. ":2: 3 channels; vrsh reads 1 (both tracks) or 2 (left, right) by itself: say which are the tracks with channels = {left = 1, right = 3}",
          road.load, p)
  local g = road.load(p, {channels = {left = 1, right = 3}})
  -- the file holds 3 decimals of mm: the road is the profile to 0.5 um
  local want = road.profile{x = x, left = l, right = r}
  same_road(g, want, 0.5e-6 + 1e-12, "LTPP ERD")
  near(g:iri().left, want:iri().left, 1e-3, 0, "IRI left (mm read as mm, not as m)")
  -- the middle sensor for both tracks
  local c = road.load(p, {channels = {h = 2}})
  local _, cl, cr = c:samples()
  near(cl[200], (l[200] + r[200]) / 2 - (l[1] + r[1]) / 2, 0, 1e-6, "middle sensor")
  check(cl[200] == cr[200], "channels = {h = 2} gives identical tracks")
  refuses(base(p) .. ":2: channels.right = 4, but the file has 3 channels", road.load, p, {channels = {left = 1, right = 4}})
  refuses(base(p) .. ":4: UNITSNAM gives channel 1 in mm, but option units = 'm' says otherwise",
          road.load, p, {channels = {left = 1, right = 3}, units = "m"})
  check(road.load(p, {channels = {left = 1, right = 3}, units = "mm"}):length() == g:length(), "units = 'mm' agrees with the header")
end)

test("ERD: keywords with blanks (old form), units per channel, unknown units and the errors of line 2", function()
  -- UNITSNAM with one unit for both channels, XUNITS in feet
  local p = file("ERDFILEV2.00\n2, 3, 1, 1, 1, 1.0, 0\nTITLE t\nUNITSNAM in\nXUNITS ft\nEND\n0 0\n1 2\n2 4\n", ".erd")
  local r = road.load(p)
  near(r:length(), 2 * 0.3048, 1e-15, 0, "XUNITS ft")
  local hl, hr = r:eval(0.3048)
  near(hl, 0.0254, 1e-12, 0, "left in inches"); near(hr, 0.0508, 1e-12, 0, "right in inches")
  -- one unit per channel, fixed width
  p = file("ERDFILEV2.00\n2,3,1,1,1,0.5,0,\nUNITSNAMmm      cm\nEND\n0 0\n1 1\n2 2\n", ".erd")
  hl, hr = road.load(p):eval(0.5)
  near(hl, 0.001, 1e-12, 0, "channel 1 in mm"); near(hr, 0.01, 1e-12, 0, "channel 2 in cm")
  refuses(":3: UNITSNAM gives 2 units for 3 channels",
          road.load, file("ERDFILEV2.00\n3,2,1,1,1,0.5,0\nUNITSNAMmm      mm\nEND\n0 0 0\n1 1 1\n", ".erd"), {channels = {left = 1, right = 3}})
  local u = file("ERDFILEV2.00\n1,2,1,1,1,0.5,0\nUNITSNAMthou\nEND\n0\n1\n", ".erd")
  refuses(base(u) .. ":3: unknown unit 'thou' in UNITSNAM (channel 1); give units = 'm', 'cm', 'mm', 'in' or 'ft'", road.load, u)
  near(select(1, road.load(u, {units = "mm"}):eval(0.5)), 0.001, 1e-12, 0, "units = gives the unit the header cannot")
  refuses(":2: ERD line 2 needs at least 6 numeric fields (channels, samples, ..., spacing)",
          road.load, file("ERDFILEV2.00\n2, 2, 1, 1, 0.5,\nEND\n", ".erd"))
  refuses(":2: ERD line 2 needs at least 6 numeric fields (channels, samples, ..., spacing) ('x' is not a number)",
          road.load, file("ERDFILEV2.00\n2, 2, 1, x, 1, 0.5\nEND\n", ".erd"))
end)

-- CSV headers and units ----------------------------------------------------------

test("CSV and ERD in m, mm, cm, in and ft give the same road", function()
  local x, l, r = profile(300, 0.05)
  local want = road.profile{x = x, left = l, right = r}
  local units = { m = 1, mm = 0.001, cm = 0.01, ["in"] = 0.0254, ft = 0.3048 }
  for name, m in pairs(units) do
    -- CSV: three header forms, x in feet
    for k, head in ipairs{ "Distance (ft),Left (%s),Right (%s)", "x [ft],left [%s],right [%s]", "x_ft,left_%s,right_%s" } do
      local t = { head:format(name, name) }
      for i = 1, #x do t[#t + 1] = string.format("%.17g,%.17g,%.17g", x[i] / 0.3048, l[i] / m, r[i] / m) end
      local g = road.load(file(table.concat(t, "\n") .. "\n"))
      same_road(g, want, 1e-15, "CSV header form " .. k .. " in " .. name)
    end
    -- ERD
    local t = { "ERDFILEV2.00", string.format("2, %d, 1, 1, 1, %.17g, 0", #x, 0.05 / 0.3048),
                string.format("UNITSNAM%-8s%s", name, name), "XUNITS  ft", "END" }
    for i = 1, #x do t[#t + 1] = string.format("%.17g %.17g", l[i] / m, r[i] / m) end
    same_road(road.load(file(table.concat(t, "\n") .. "\n", ".erd")), want, 1e-15, "ERD in " .. name)
  end
end)

test("CSV header units: every form read, an unreadable unit or a contradiction refused", function()
  local p = file("Distance (m),Elevation (mm)\n0,0\n0.5,1\n1,2\n1.5,1\n")
  near(select(1, road.load(p):eval(1)), 0.002, 1e-12, 0, "Elevation (mm)")
  near(select(1, road.load(p, {units = "mm"}):eval(1)), 0.002, 1e-12, 0, "an option that agrees")
  refuses(base(p) .. ":1: column 2 ('Elevation (mm)') is in mm by its header, but option units = 'm' says otherwise",
          road.load, p, {units = "m"})
  p = file("x [ft],height_in\n0,0\n1,1\n2,2\n")
  local r = road.load(p)
  near(r:length(), 0.6096, 1e-15, 0, "x [ft]"); near(select(1, r:eval(0.3048)), 0.0254, 1e-12, 0, "height_in")
  refuses(base(p) .. ":1: column 1 ('x [ft]') is in ft by its header, but option xunits = 'm' says otherwise", road.load, p, {xunits = "m"})
  -- blank-separated, the unit comes apart from its name: "Elevation (mm)" is one column
  near(select(1, road.load(file("Distance (m) Elevation (mm)\n0 0\n1 3\n")):eval(1)), 0.003, 1e-12, 0, "blank-separated header")
  near(select(1, road.load(file("x/m\th/mm\n0\t0\n1\t3\n")):eval(1)), 0.003, 1e-12, 0, "h/mm, tab-separated")
  -- a row of units under the names
  near(select(1, road.load(file("Distance,Elevation\nm,mm\n0,0\n1,3\n")):eval(1)), 0.003, 1e-12, 0, "a row of units")
  -- no unit written: metres; a name suffix that is not a unit is no unit
  near(select(1, road.load(file("x,h_left,h_right\n0,0,0\n1,0.003,0.004\n")):eval(1)), 0.003, 1e-12, 0, "no unit: metres")
  local q = file("x,h (furlong)\n0,0\n1,1\n")
  refuses(base(q) .. ":1: cannot read the unit 'furlong' of column 2 ('h (furlong)'): give units = 'm', 'cm', 'mm', 'in' or 'ft'", road.load, q)
  near(select(1, road.load(q, {units = "mm"}):eval(1)), 0.001, 1e-12, 0, "units = for an unreadable header unit")
  q = file("x (chain),h\n0,0\n1,0.001\n")
  refuses(base(q) .. ":1: cannot read the unit 'chain' of column 1 ('x (chain)'): give xunits = 'm', 'cm', 'mm', 'in' or 'ft'", road.load, q)
  refuses("option 'xunits' must be 'm', 'km', 'mi', 'ft', 'in', 'cm', 'mm' or 'um' (got yd)", road.load, q, {xunits = "yd"})
  near(road.load(q, {xunits = "km"}):length(), 1000, 1e-12, 0, "xunits = 'km'")
  -- an unused column may have any header
  near(select(1, road.load(file("x,h,comment (free text)\n0,0,a\n1,0.002,b\n"), {columns = {x = 1, h = 2}}):eval(1)), 0.002, 1e-12, 0,
       "an unused column's header is not read")
end)

-- missing values and implausible steps ---------------------------------------------

test("missing = -9999: samples dropped and bridged; without it, the step is refused with the line and a hint", function()
  local x, l = profile(2000, 0.025)
  local t, want = { "x_m,h_mm" }, {}
  local bad = { [101] = true, [102] = true, [103] = true, [700] = true, [1500] = true }
  for i = 1, #x do t[#t + 1] = string.format("%.17g,%.17g", x[i], bad[i] and -9999 or 1000 * l[i]) end
  local p = file(table.concat(t, "\n") .. "\n")
  refuses(base(p) .. ":102: the height jumps 10 m between samples 0.025 m apart (-9999 after " .. string.format("%.9g", 1000 * l[100]) ..
          " in the file), far beyond any road: a missing-value code (missing = -9999) or heights in another unit (units = ...)? " ..
          "(max_step = 0.5 m plus a 50% grade is the limit; raise it for a real step)", road.load, p)
  local g = road.load(p, {missing = -9999})
  check(g:info().missing == 5, "info().missing = %s", tostring(g:info().missing))
  check(tostring(g):find(", 5 missing samples", 1, true), "tostring: %s", tostring(g))
  -- the bridged road is the profile with those samples interpolated linearly
  for i = 1, #x do
    want[i] = l[i]
    if bad[i] then
      local a, b = i - 1, i + 1
      while bad[a] do a = a - 1 end
      while bad[b] do b = b + 1 end
      want[i] = l[a] + (l[b] - l[a]) * (x[i] - x[a]) / (x[b] - x[a])
    end
  end
  same_road(g, road.profile{x = x, h = want}, 1e-15, "bridged")
  -- the IRI of the bridged road is that of the true profile (the 0.8 vs 4.0 of the issue)
  near(g:iri().left, road.profile{x = x, h = l}:iri().left, 0.02, 0, "IRI with the gaps bridged")
  -- missing values at the ends are dropped: the road starts at the first measured sample
  local e = road.load(file("x,left,right\n0,-9999,0\n1,0.001,-9999\n2,0.002,0.001\n3,0.003,0.002\n4,-9999,0.004\n"), {missing = -9999})
  check(#e == 2 and e:length() == 1, "ends dropped: %d samples, %g m", #e, e:length())
  check(e:info().missing == 3, "missing %s", tostring(e:info().missing))
  refuses(":6: fewer than 2 samples with both tracks measured (the other 4 hold the missing-value code -9999)", road.load,
          file("x,h\n0,-9999\n1,-9999\n2,0\n3,-9999\n4,-9999\n"), {missing = -9999})
  -- a real step is kept with max_step; a jump of heights read in the wrong unit is refused
  local s = file("x,h\n0,0\n0.05,0\n0.1,0.8\n0.15,0.8\n")
  refuses(":4: the height jumps 0.8 m", road.load, s)
  near(select(1, road.load(s, {max_step = 1}):eval(0.15)), 0.8, 1e-12, 0, "max_step = 1 allows an 0.8 m step")
  -- heights in mm read as metres
  refuses(":3: the height jumps 12 m between samples 0.025 m apart (12 after 0 in the file)", road.load, file("x,h\n0,0\n0.025,12\n0.05,14\n"))
  refuses(":3: height out of range: the height is 20000 m from the first sample (at most 10000 m)", road.load,
          file("x,h\n0,0\n1e5,2e4\n"), {max_step = math.huge})
  -- a structural error comes before an implausible height
  refuses(":4: expected 2 columns like the first data line, got 3", road.load, file("x,h\n0,0\n1,50\n2,0,0\n"))
end)

-- decimal commas, separators ---------------------------------------------------------

test("decimal commas and semicolons are found, or given with sep and decimal", function()
  local p = file("0;0\n0,125;0,0137\n0,25;0,015\n")
  local r = road.load(p)
  near(r:length(), 0.25, 1e-15, 0, "length"); near(select(1, r:eval(0.125)), 0.0137, 1e-12, 0, "0,0137")
  near(select(1, road.load(file("x;h\n0;0\n0,5;-0,001\n"), {sep = ";", decimal = ","}):eval(0.5)), -0.001, 1e-12, 0, "sep and decimal given")
  near(select(1, road.load(file("0 0\n0,5 0,001\n1 0,002\n")):eval(0.5)), 0.001, 1e-12, 0, "blank-separated decimal commas")
  near(select(1, road.load(file("0\t0\n0,5\t0,001\n")):eval(0.5)), 0.001, 1e-12, 0, "tab-separated decimal commas")
  -- exporters end every line with the separator
  near(select(1, road.load(file("x,h,\n0,0,\n1,0.002,\n")):eval(1)), 0.002, 1e-12, 0, "a trailing separator on every line")
  -- what it looks like when the options say otherwise
  local q = file("0;0\n0,125;0,0137\n")
  -- with sep = ',' the first line "0;0" is one cell, not a number: a header; then "125;0" is no number
  refuses(base(q) .. ":2: column 2 is not a finite number ('125;0') (a ';'-separated file? give sep = ';')", road.load, q, {sep = ","})
  refuses(base(q) .. ":2: column 1 is not a finite number ('0,125') (a decimal comma? give decimal = ',')", road.load, q, {decimal = "."})
  refuses("road.load: options 'sep' and 'decimal' cannot both be ','", road.load, q, {sep = ",", decimal = ","})
  refuses("road.load: option 'sep' must be ',', ';', '\\t' or ' ' (blanks) (got |)", road.load, q, {sep = "|"})
  refuses("road.load: option 'decimal' must be '.' or ',' (got number)", road.load, q, {decimal = 1})
end)

-- columns, channels, dx ------------------------------------------------------------

test("more columns than three, or none for x: columns, dx", function()
  local p = file("x,left,centre,right\n0,0,0,0\n1,0.001,0.002,0.003\n2,0.002,0.004,0.006\n")
  refuses(base(p) .. ":2: expected 2 columns (x,h) or 3 (x,left,right), got more than 3 (4): say which are x and the tracks with columns = {x = 1, left = 2, right = 4}",
          road.load, p)
  local a, b = road.load(p, {columns = {x = 1, left = 2, right = 4}}):eval(2)
  near(a, 0.002, 1e-12, 0, "left = column 2"); near(b, 0.006, 1e-12, 0, "right = column 4")
  a, b = road.load(p, {columns = {x = "x", left = "Left", right = "right"}}):eval(1)
  near(a, 0.001, 1e-12, 0, "by name, any case"); near(b, 0.003, 1e-12, 0, "by name")
  a, b = road.load(p, {columns = {x = 1, h = "centre"}}):eval(1)
  check(a == b and math.abs(a - 0.002) < 1e-12, "h = 'centre': %g %g", a, b)
  refuses(base(p) .. ":1: no column named 'middle' (columns.right) in the header ('x', 'left', 'centre', 'right')",
          road.load, p, {columns = {x = 1, left = 2, right = "middle"}})
  refuses(base(p) .. ":2: columns.right = 5, but the first data line has 4 columns", road.load, p, {columns = {x = 1, left = 2, right = 5}})
  refuses(base(p) .. ":2: columns gives no x column: give columns.x, or dx = for a file without x", road.load, p, {columns = {left = 2, right = 4}})
  refuses("road.load: columns: give both 'left' and 'right' (or 'h' for both tracks)", road.load, p, {columns = {x = 1, left = 2}})
  refuses("road.load: columns: give either 'h' or 'left' and 'right', not both", road.load, p, {columns = {x = 1, h = 2, left = 2, right = 3}})
  refuses("road.load: columns.left must be a column number 1, 2, ... (got 0)", road.load, p, {columns = {x = 1, left = 0, right = 3}})
  refuses("road.load: columns: unknown option 'rigth' (did you mean 'right'?)", road.load, p, {columns = {x = 1, left = 2, rigth = 3}})
  refuses("road.load: options 'dx' and 'columns.x' exclude each other", road.load, p, {dx = 0.1, columns = {x = 1, h = 2}})
  -- heights alone, spaced by dx (in xunits)
  local h = file("# left right, mm\n0 0\n1 2\n2 4\n3 6\n")
  local r = road.load(h, {dx = 0.1, units = "mm"})
  near(r:length(), 0.3, 1e-15, 0, "dx"); near(select(2, r:eval(0.2)), 0.004, 1e-12, 0, "right at 0.2 m")
  near(road.load(h, {dx = 1, xunits = "ft", units = "mm"}):length(), 3 * 0.3048, 1e-15, 0, "dx in xunits")
  local one = file("0\n0.001\n0.002\n")
  refuses(base(one) .. ":1: expected 2 columns (x,h) or 3 (x,left,right), got 1 (heights alone need dx =, the spacing)", road.load, one)
  near(road.load(one, {dx = 0.25}):length(), 0.5, 1e-15, 0, "one column of heights with dx")
  refuses(base(p) .. ":2: 4 columns without x (dx = given): say which are the tracks with columns = {left = 1, right = 2}", road.load, p, {dx = 0.5})
  near(select(2, road.load(p, {dx = 0.5, columns = {left = 2, right = 3}}):eval(0.5)), 0.002, 1e-12, 0, "dx with columns")
end)

-- stationing --------------------------------------------------------------------------

test("stationing: decreasing x with reverse = true; duplicate stations name the line", function()
  local p = file("station_m,h\n100,0\n99.5,0.001\n99,0.003\n98.5,0.002\n")
  refuses(base(p) .. ":3: x is not increasing (99.5 after 100): x decreasing down the file needs reverse = true", road.load, p)
  local r = road.load(p, {reverse = true})
  -- the road runs in the file's order (the direction of measurement)
  check(#r == 4 and r:length() == 1.5, "%d samples, %g m", #r, r:length())
  near(select(1, r:eval(1)), 0.003, 1e-12, 0, "x = 1 m is station 99")
  refuses(":4: x is not decreasing (reverse = true) (99.5 after 99.5): a duplicate station", road.load,
          file("x,h\n100,0\n99.5,0.001\n99.5,0.003\n"), {reverse = true})
  refuses(":3: x is not decreasing (reverse = true) (1 after 0)", road.load, file("x,h\n0,0\n1,0.001\n2,0.002\n"), {reverse = true})
  refuses(":4: x is not increasing (1 after 1): a duplicate station", road.load, file("x,h\n0,0\n1,1e-3\n1,2e-3\n"))
  refuses("road.load: option 'reverse' must be true or false (got number)", road.load, p, {reverse = 1})
end)

test("options a format does not take are refused, naming the format", function()
  local csv = file("x,h\n0,0\n1,0.001\n")
  local erd = file("ERDFILEV2.00\n1,2,1,1,1,0.5,0\nEND\n0\n0.001\n", ".erd")
  refuses(base(csv) .. ": option 'channels' is for ERD files (CSV: columns =); this is an CSV file", road.load, csv, {channels = {left = 1, right = 2}})
  refuses(base(erd) .. ": option 'columns' is for CSV files (ERD: channels =); this is an ERD file", road.load, erd, {columns = {x = 1, h = 2}})
  refuses(base(erd) .. ": option 'dx' is for CSV files; this is an ERD file", road.load, erd, {dx = 0.5})
  refuses(base(csv) .. ": option 'v' is for OpenCRG files; this is an CSV file", road.load, csv, {v = {left = 1, right = -1}})
  refuses("road.load: option 'max_step' must be > 0 m (got -1; math.huge for no limit)", road.load, csv, {max_step = -1})
  refuses("road.load: option 'missing' must be a number (got string)", road.load, csv, {missing = "-9999"})
  refuses("road.load: unknown option 'colums' (did you mean 'columns'?)", road.load, csv, {colums = {}})
end)
