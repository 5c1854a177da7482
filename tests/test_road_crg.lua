-- test_road_crg.lua — OpenCRG files (issue 14): hand-written files in the
-- layouts of the specification (formatted fields that touch, '*' NaN
-- placeholders, long and kernel records, binary big-endian data built here
-- with string.pack, NaN padding), the tracks picked at lateral offsets, the
-- errors with line or byte offset, and files written by r:save read back.

local function file(text, suffix)
  local p = tmpname(suffix or ".crg")
  local f = assert(io.open(p, "wb")); f:write(text); f:close()
  return p
end

local function refuses(text, f, ...)
  local ok, err = pcall(f, ...)
  if ok then error("expected an error containing '" .. text .. "', but the call succeeded", 2) end
  if not tostring(err):find(text, 1, true) then error("error '" .. tostring(err) .. "' lacks '" .. text .. "'", 2) end
end

local function base(p) return p:match("[^/]+$") end
local NaN = 0 / 0

-- a grid: nu rows of 5 long sections at v = -1, -0.5, 0, 0.5, 1 (right to left)
local V = { -1, -0.5, 0, 0.5, 1 }
local function z(i, k) return 0.001 * i * k + 0.0003 * ((i * 7 + k * 3) % 11) - 0.002 * k end

local function header(fmt, nu, opts)
  opts = opts or {}
  local t = { "* a CRG file written by hand for vrsh's tests", "$CT", "five long sections, 1 m apart along u, 0.5 m across", "$",
    "$ROAD_CRG                                         ! crg road parameters",
    "REFERENCE_LINE_START_U   = 100.0", opts.noend and "* no end" or string.format("REFERENCE_LINE_END_U     = %.1f", 100 + (nu - 1)),
    opts.noinc and "* no increment" or "REFERENCE_LINE_INCREMENT = 1.0",
    "LONG_SECTION_V_RIGHT     =-1.00", "LONG_SECTION_V_LEFT      = 1.00", "LONG_SECTION_V_INCREMENT = 0.50",
    "REFERENCE_LINE_START_PHI = 0.3                    ! heading: not read", "$",
    "$KD_DEFINITION", "#:" .. fmt, "U:reference line u,m,100.0,1.0", "D:reference line slope,m/m" }
  for k = 1, 5 do t[#t + 1] = string.format("D:long section %d,m", k) end
  t[#t + 1] = "$"
  t[#t + 1] = "$$$$$$$$10$$$$$$$$20$$$$$$$$30$$$$$$$$40$$$$$$$$50$$$$$$$$60$$$$$$$$70$$$$$$$$80"
  return table.concat(t, "\n") .. "\n"
end

-- row i: the slope channel (ignored) and the five sections
local function row(i, nan)
  local r = { 0.01 }
  for k = 1, 5 do r[k + 1] = (nan and nan[i] and nan[i][k]) and NaN or z(i, k) end
  return r
end

-- a formatted field of w characters: '*' for NaN, numbers as wide as fits
-- (negative ones touch the field before)
local function fmtfield(v, w)
  if v ~= v then return string.rep("*", w) end
  local d = w - 3
  local s = string.format("%." .. d .. "f", v)
  while #s > w do d = d - 1; s = string.format("%." .. d .. "f", v) end
  return string.rep(" ", w - #s) .. s
end

-- the two tracks expected at v = vl, vr after NaN filling, row by row
local function expect(nu, vl, vr, nan)
  local L, R = {}, {}
  for i = 0, nu - 1 do
    local zz = row(i, nan)
    local s = {}
    for k = 1, 5 do s[k] = zz[k + 1] end
    for k = 2, 5 do if s[k] ~= s[k] then s[k] = s[k - 1] end end
    for k = 4, 1, -1 do if s[k] ~= s[k] then s[k] = s[k + 1] end end
    local function at(v)
      local j = 1
      while j < 4 and V[j + 1] <= v do j = j + 1 end
      local w = (v - V[j]) / (V[j + 1] - V[j])
      if w == 0 then return s[j] elseif w == 1 then return s[j + 1] end
      return (1 - w) * s[j] + w * s[j + 1]
    end
    L[i + 1], R[i + 1] = at(vl), at(vr)
  end
  for i = #L, 1, -1 do L[i] = L[i] - L[1]; R[i] = R[i] - R[1] end
  return L, R
end

local function check_tracks(r, L, R, tol, what)
  local x, l, rr = r:samples()
  check(#l == #L, "%s: %d rows, want %d", what, #l, #L)
  for i = 1, #L do
    if math.abs(l[i] - L[i]) > tol or math.abs(rr[i] - R[i]) > tol then
      error(string.format("%s: row %d: %.17g/%.17g, want %.17g/%.17g", what, i, l[i], rr[i], L[i], R[i]), 2)
    end
    -- r:eval at a row is the row's height (the spline passes through the samples)
    local hl, hr = r:eval(x[i])
    if math.abs(hl - l[i]) > 1e-15 or math.abs(hr - rr[i]) > 1e-15 then error(what .. ": eval differs at row " .. i, 2) end
  end
end

local NU = 30
local HOLES = { [4] = { [1] = true }, [9] = { [5] = true, [4] = true }, [12] = { [1] = true, [2] = true } }

test("LRFI: fields of 10 characters that touch, '*' NaN, tracks at +-0.9 m between sections", function()
  local t = { header("LRFI", NU) }
  for i = 0, NU - 1 do
    local f = {}
    for _, v in ipairs(row(i, HOLES)) do f[#f + 1] = fmtfield(v, 10) end
    t[#t + 1] = table.concat(f)
  end
  local text = table.concat(t, "\n") .. "\n"
  check(text:find("%d%-0%.00"), "fields touch somewhere")
  local p = file(text)
  local r = road.load(p)
  local L, R = expect(NU, 0.9, -0.9, HOLES)
  check_tracks(r, L, R, 1e-12, "LRFI default v")
  check(r:length() == NU - 1 and r:info().dx == 1, "u: %g m every %g", r:length(), r:info().dx)
  check(r:info().v.left == 0.9 and r:info().v.right == -0.9, "info().v")
  -- chosen offsets: exactly on sections, and between them
  L, R = expect(NU, 0.5, -1, HOLES)
  check_tracks(road.load(p, {v = {left = 0.5, right = -1}}), L, R, 1e-12, "LRFI v on sections")
  L, R = expect(NU, 0.2, 0.2, HOLES)
  check_tracks(road.load(p, {v = {left = 0.2, right = 0.2}}), L, R, 1e-12, "one offset for both")
  refuses(base(p) .. ": v.left = 1.5 m is outside the long sections (-1 .. 1 m)", road.load, p, {v = {left = 1.5, right = -0.9}})
  refuses("road.load: option 'v' must have left >= right: v grows to the left (got left -0.9, right 0.9)", road.load, p, {v = {left = -0.9, right = 0.9}})
  refuses(base(p) .. ": option 'units' is for CSV and ERD files; this is an OpenCRG file (OpenCRG heights are metres with NaN for missing values)",
          road.load, p, {units = "mm"})
end)

test("LDFI and KRFI: 20-character fields over two records a row; kernel records filled continuously, NaN at the end", function()
  local t = { header("LDFI", NU) }
  for i = 0, NU - 1 do
    local r = row(i, HOLES)
    local a, b = {}, {}
    for k = 1, 4 do a[k] = fmtfield(r[k], 20) end
    for k = 5, 6 do b[#b + 1] = fmtfield(r[k], 20) end
    t[#t + 1] = table.concat(a); t[#t + 1] = table.concat(b)
  end
  local L, R = expect(NU, 0.9, -0.9, HOLES)
  check_tracks(road.load(file(table.concat(t, "\n") .. "\n")), L, R, 1e-15, "LDFI")
  -- kernel: 8 fields of 10 per record whatever the row; the last record padded with '*'
  local vals = {}
  for i = 0, NU - 1 do for _, v in ipairs(row(i, HOLES)) do vals[#vals + 1] = v end end
  while #vals % 8 ~= 0 do vals[#vals + 1] = NaN end
  t = { header("KRFI", NU) }
  for j = 1, #vals, 8 do
    local f = {}
    for k = j, j + 7 do f[#f + 1] = fmtfield(vals[k], 10) end
    t[#t + 1] = table.concat(f)
  end
  check_tracks(road.load(file(table.concat(t, "\n") .. "\n")), L, R, 1e-12, "KRFI")
end)

-- binary data, built here: big-endian IEEE floats or doubles
local function binary(fmt, nu, opts)
  opts = opts or {}
  local dbl, long = fmt:sub(2, 2) == "D", fmt:sub(1, 1) == "L"
  local code, size = dbl and ">d" or ">f", dbl and 8 or 4
  local parts = { header(fmt, nu, opts) }
  local nvals = 0
  for i = 0, (opts.rows or nu) - 1 do
    local r = row(i, HOLES)
    for _, v in ipairs(r) do parts[#parts + 1] = string.pack(code, v); nvals = nvals + 1 end
    if long then   -- a row fills whole 80-byte records
      local used = #r * size
      parts[#parts + 1] = string.rep(string.pack(code, NaN), ((80 - used % 80) % 80) // size)
      nvals = 0
    end
  end
  if not long and not opts.nopad then
    while (nvals * size) % 80 ~= 0 do parts[#parts + 1] = string.pack(code, NaN); nvals = nvals + 1 end
  end
  return table.concat(parts) .. (opts.tail or "")
end

test("KRBI, KDBI, LRBI, LDBI: binary data with NaN padding, floats exact as floats", function()
  for _, fmt in ipairs{ "KRBI", "KDBI", "LRBI", "LDBI" } do
    local dbl = fmt:sub(2, 2) == "D"
    local r = road.load(file(binary(fmt, NU)))
    local L, R = expect(NU, 0.9, -0.9, HOLES)
    if not dbl then   -- the file holds floats: the expected tracks from the floats
      local f = function(v) return string.unpack(">f", string.pack(">f", v)) end
      local keep = row
      row = function(i, nan) local q = keep(i, nan); for k = 1, #q do q[k] = f(q[k]) end; return q end
      L, R = expect(NU, 0.9, -0.9, HOLES)
      row = keep
    end
    check_tracks(r, L, R, dbl and 0 or 1e-15, fmt)
  end
  -- the format line may be left out: KRBI is the default
  local text = binary("KRBI", NU):gsub("#:KRBI\n", "", 1)
  check(#road.load(file(text)) == NU, "no #: line reads KRBI")
end)

test("errors name the line, or the byte offset in binary data", function()
  refuses(":15: unknown data format '#:LRXI' (OpenCRG: L or K, R or D, F or B, then I, e.g. KRBI or LRFI)",
          road.load, file(header("LRXI", 3) .. " 0.0\n"))
  local noinc = header("LRFI", 3, { noinc = true }):gsub("U:reference line u,m,100.0,1.0\n", "")
  local p = file(noinc .. string.rep(" 0.0000000", 6) .. "\n")
  refuses(base(p) .. ":23: missing mandatory key REFERENCE_LINE_INCREMENT (the u step) in $ROAD_CRG", road.load, p)
  -- without REFERENCE_LINE_INCREMENT the U: channel's increment is taken
  local txt = header("LRFI", 3, { noinc = true, noend = true }):gsub("U:reference line u,m,100.0,1.0", "U:reference line u,m,100.0,0.5")
  local rows = {}
  for i = 0, 2 do local f = {}; for _, v in ipairs(row(i)) do f[#f + 1] = fmtfield(v, 10) end; rows[#rows + 1] = table.concat(f) end
  local q = road.load(file(txt .. table.concat(rows, "\n") .. "\n"))
  check(q:info().dx == 0.5, "U: increment: dx %g", q:info().dx)
  -- a text block shorter than REFERENCE_LINE_END_U says
  local short = file(header("LRFI", 5) .. table.concat(rows, "\n") .. "\n")
  refuses(base(short) .. ":27: the data block has 3 rows, the header says 5 (REFERENCE_LINE_START_U .. END_U every INCREMENT)", road.load, short)
  -- a binary block shorter than the header says: the byte offset of its end
  local b = binary("KDBI", 10, { rows = 7 })
  local hb = #header("KDBI", 10)
  local bp = file(b)
  refuses(base(bp) .. ": byte " .. #b .. ": the data block has 7 rows, the header says 10", road.load, bp)
  -- cut inside a number, inside a row
  local cut = file(binary("KRBI", 10, { nopad = true }):sub(1, -3))
  refuses(": byte " .. (hb + 10 * 6 * 4 - 4) .. ": the data block ends inside a number (of 4 bytes)", road.load, cut)
  local inrow = file(binary("KDBI", 10, { nopad = true }):sub(1, -17))
  refuses(": byte " .. (hb + 10 * 6 * 8 - 16) .. ": the data block ends inside a row (4 of 6 values)", road.load, inrow)
  -- an all-NaN row inside the data (NaN is padding only at the end)
  local nanrow = header("LRFI", 3) .. rows[1] .. "\n" .. string.rep("**********", 6) .. "\n" .. rows[3] .. "\n"
  refuses(":26: every long section is NaN in row 2 (only the end of the block may be NaN padding)", road.load, file(nanrow))
  refuses(":26: 'x.00111111' is not a number (nor a '*' placeholder for NaN)", road.load,
          file(header("LRFI", 3) .. rows[1] .. "\n" .. " 0.0000000" .. "x.00111111" .. rows[1]:sub(21) .. "\n"))
  refuses(": no long sections: $KD_DEFINITION needs 'D:long section ...,m' lines", road.load,
          file("$CT\nnothing\n$\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$\n$$$$\n"))
  refuses(":5: only one long section (OpenCRG needs at least 2)", road.load,
          file("$CT\n$\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\n$\n$$$$\n 0.0\n 0.1\n"))
  refuses(":2: no data block (the $$$$ line that starts it is missing)", road.load, file("$CT\n$ROAD_CRG\n"))
  refuses(":3: $ROAD_CRG_FILE (data in another file) is not read by vrsh: load the file it names", road.load,
          file("$CT\n$\n$ROAD_CRG_FILE\nother.crg\n$\n"))
  refuses(":4: long sections must be numbered 1 .. 2 once each (section 2 is missing or twice)", road.load,
          file("$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\nD:long section 3,m\n$\n$$$$\n"))
  refuses(":7: the unit of a long section must be m (got 'mm')", road.load,
          file("$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$KD_DEFINITION\n#:LRFI\nD:long section 1,m\nD:long section 2,mm\n$\n$$$$\n"))
  refuses(":3: REFERENCE_LINE_INCREMENT is not a number", road.load, file("$CT\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = one\n$$$$\n"))
end)

test("sections given 'at v =' in any order, the default at a narrow grid, the name or a '$' first line marks the format", function()
  local t = { "$CT", "$", "$ROAD_CRG", "REFERENCE_LINE_INCREMENT = 0.25", "$", "$KD_DEFINITION", "#:LRFI",
              "D:long section at v = 0.4,m", "D:long section at v = -0.4,m", "$", "$$$$" }
  for i = 0, 99 do t[#t + 1] = fmtfield(0.01 * math.sin(i / 5), 10) .. fmtfield(-0.02 * math.sin(i / 7), 10) end
  local p = file(table.concat(t, "\n") .. "\n", ".txt")            -- not .crg: found by its '$' first line
  local r = road.load(p)
  -- +-0.9 lies outside +-0.4: the default takes the outermost sections
  check(r:info().v.left == 0.4 and r:info().v.right == -0.4, "v %g %g", r:info().v.left, r:info().v.right)
  local _, l, rr = r:samples()
  near(l[50], 0.01 * math.sin(49 / 5), 0, 1e-7, "left is the section at v = +0.4")
  near(rr[50], -0.02 * math.sin(49 / 7), 0, 1e-7, "right is the section at v = -0.4")
  refuses(": v.right = -0.9 m is outside the long sections (-0.4 .. 0.4 m)", road.load, p, {v = {left = 0.3, right = -0.9}})
end)

test("files written by r:save: KRBI (the default for .crg), KDBI exact, LRFI and LDFI; a second round trip is bit-exact", function()
  local g = road.iso8608{class = "C", length = 80, seed = 21}
  local _, l0, r0 = g:samples()
  local function f32(v) return (string.unpack(">f", string.pack(">f", v))) end
  for _, kind in ipairs{ "KRBI", "KDBI", "LRFI", "LDFI" } do
    local p = tmpname(".crg")
    check(g:save(p, kind ~= "KRBI" and {crg = kind} or nil) == g, "save returns the road")
    local fh = io.open(p, "rb"); local text = fh:read("a"); fh:close()
    check(text:find("#:" .. kind, 1, true), "%s: format line", kind)
    local q = road.load(p)
    check(#q == #g and q:info().dx == g:info().dx, "%s: %d samples every %g", kind, #q, q:info().dx)
    local _, l, r = q:samples()
    for i = 1, #l0 do
      local wl, wr
      if kind == "KRBI" then wl, wr = f32(l0[i]), f32(r0[i])
      elseif kind == "KDBI" then wl, wr = l0[i], r0[i]
      elseif kind == "LRFI" then wl, wr = tonumber(string.format("%.7f", l0[i])), tonumber(string.format("%.7f", r0[i]))
      else wl, wr = l0[i], r0[i] end
      local tol = kind == "LDFI" and 1e-17 or 0
      if math.abs(l[i] - wl) > tol or math.abs(r[i] - wr) > tol then
        error(string.format("%s: sample %d: %.17g/%.17g, want %.17g/%.17g", kind, i, l[i], r[i], wl, wr))
      end
    end
    local p2 = tmpname(".crg")
    q:save(p2, {crg = kind})
    local q2 = road.load(p2)
    local _, l2, r2 = q2:samples()
    for i = 1, #l do if l2[i] ~= l[i] or r2[i] ~= r[i] then error(kind .. ": the second round trip differs at " .. i) end end
  end
  -- the offsets a CRG road was read at are written back
  local p = tmpname(".crg")
  g:save(p, {crg = "KDBI"})
  local a = road.load(p, {v = {left = 0.9, right = 0.9}})
  local p3 = tmpname(".crg")
  a:save(p3, {format = "crg"})
  check(road.load(p3):info().v.left == 0.9, "equal offsets are written at the default +-0.9 m")
  refuses("road:save: option 'crg' must be 'KRBI', 'KDBI', 'LRFI' or 'LDFI' (got 'KRFI'; did you mean 'KRBI'?)", g.save, g, tmpname(".crg"), {crg = "KRFI"})
  refuses("road:save: option 'crg' (the CRG data format) needs format = 'crg' (got 'csv')", g.save, g, tmpname(".csv"), {format = "csv", crg = "KDBI"})
end)
