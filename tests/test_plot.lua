-- test_plot.lua — gnuplot output (lua/plot.lua): PNG/SVG files with the
-- requested size, dumb text of the requested size, and clean errors.
local plot = require "vrsh.plot"

local function readall(p) local f = io.open(p, "rb"); if not f then return nil end local s = f:read("a"); f:close(); return s end
local function be32(s, i) local a, b, c, d = s:byte(i, i + 3); return ((a * 256 + b) * 256 + c) * 256 + d end
local function tmpdir()
  local d = tmpname(".d"); assert(os.execute('mkdir -p "' .. d .. '"'))
  return d
end
local function listdir(d)
  local t, p = {}, io.popen('ls -A "' .. d .. '"')
  for l in p:lines() do t[#t + 1] = l end
  p:close(); table.sort(t); return table.concat(t, " ")
end

local rows = {}
for _, c in ipairs { "C", "D" } do
  for v = 10, 120, 22 do rows[#rows + 1] = { class = c, speed = v, kdmin = (c == "C" and 0.9 or 0.7) - v / 400, sd = 0.02 } end
end

test("PNG file: signature and pixel size", function()
  local d = tmpdir()
  local p = d .. "/kdmin.png"
  local r = plot.curves { rows = rows, x = "speed", y = "kdmin", by = "class", yerr = "sd", file = p,
                          size = { 320, 200 }, title = "kdmin vs speed", hlines = { { y = 0.5, title = "limit" } } }
  check(r == p, "returns the path (%s)", tostring(r))
  local s = readall(p)
  check(s and s:sub(1, 8) == "\137PNG\r\n\26\n", "PNG signature")
  check(s:sub(13, 16) == "IHDR" and be32(s, 17) == 320 and be32(s, 21) == 200,
        "IHDR says %dx%d", be32(s, 17), be32(s, 21))
  check(listdir(d) == "kdmin.png", "no temporaries left: %s", listdir(d))
  os.execute('rm -rf "' .. d .. '"')
end)

test("SVG file: root element, size and labels", function()
  local p = tmpname(".svg")
  plot.curves { curves = { { x = { 0, 1, 2 }, y = { 0, 1, 4 }, title = "squares_1" } }, file = p, size = { 640, 480 },
                xlabel = "multiplier", ylabel = "nu" }
  local s = readall(p)
  check(s and s:find("^%s*<%?xml") and s:find("<svg"), "not an SVG document")
  check(s:find('viewBox="0 0 640 480"'), "viewBox of the requested size")
  check(s:find("squares_1", 1, true) and s:find(">multiplier<", 1, true), "title and label (noenhanced) in the SVG")
  check(s:find("</svg>%s*$"), "SVG complete")
end)

test("metric vs multiplier: one curve per family, several y columns", function()
  local mrows = {}
  for _, fam in ipairs { "KT", "K" } do
    for m = 0.5, 2.5, 0.5 do mrows[#mrows + 1] = { family = fam, multiplier = m, nu = 1 + 0.2 * m, nu2 = 1 + 0.1 * m } end
  end
  local p = tmpname(".svg")
  plot.curves { rows = mrows, x = "multiplier", y = { "nu", "nu2" }, by = "family", file = p,
                hlines = { 1.56 } }
  local s = io.open(p):read("a")
  for _, t in ipairs { "nu family KT", "nu family K", "nu2 family KT", "nu2 family K" } do
    check(s:find(">" .. t .. "<", 1, true), "curve title %q missing", t)
  end
  check(s:find(">multiplier<", 1, true), "x label defaults to the x column")
end)

test("dumb output has the requested size", function()
  local txt = plot.curves { curves = { { x = { 1, 2, 3 }, y = { 3, 1, 2 } } }, size = { 61, 17 }, print = false, title = "TTL" }
  local n = 0
  for line in txt:gmatch("([^\n]*)\n") do
    n = n + 1
    check(#line == 61, "line %d is %d characters wide", n, #line)
  end
  check(n == 17, "%d lines", n)
  check(txt:find("TTL", 1, true), "title drawn")
end)

test("series plots res:series columns, kN, within t0..t1", function()
  local asked = {}
  local res = { series = function(self, name)
    asked[#asked + 1] = name
    local t = {}
    for k = 1, 2001 do t[k] = (k - 1) * 1e-3 end
    if name == "t" then return t end
    if name ~= "F1L" and name ~= "F2L" then error("result:series: unknown column '" .. name .. "'") end
    local y = {}
    -- 40..60 kN inside the window 0.5..1.5 s, 1000 kN outside it
    for k = 1, #t do y[k] = (t[k] >= 0.5 and t[k] <= 1.5) and 50000 + 10000 * math.sin(2 * math.pi * 3 * t[k]) or 1e6 end
    return y
  end }
  local txt = plot.series(res, { "F1L", "F2L" }, { t0 = 0.5, t1 = 1.5, size = { 70, 20 }, print = false })
  check(table.concat(asked, ",", 1, 3) == "t,F1L,F2L", "asked for %s", table.concat(asked, ","))
  check(txt:find("time %(s%)"), "x axis label")
  local svg = tmpname(".svg")
  plot.series(res, "F1L", { file = svg, t0 = 0.5, t1 = 1.5 })
  check(io.open(svg):read("a"):find("wheel force (kN)", 1, true), "y axis label in the SVG")
  -- y tics are in kN: the curve spans 40..60 kN, so 60 appears and 60000 does not
  check(txt:find(" 60 ") and not txt:find("60000") and not txt:find("1000"), "kN scale, window only:\n%s", txt)
  fails("plot.series: .*unknown column 'F9X'", plot.series, res, { "F9X" }, { print = false })
  fails("plot.series: argument 'res' must be a simulation result", plot.series, 42, { "F1L" })
end)

test("gnuplot errors are Lua errors; old file kept", function()
  local d = tmpdir()
  local p = d .. "/x.svg"
  plot.curves { curves = { { x = { 1, 2 }, y = { 1, 2 } } }, file = p }
  local before = readall(p)
  fails("plot.curves: gnuplot failed", plot.curves,
        { curves = { { x = { 1, 2 }, y = { 0 / 0, 0 / 0 } } }, file = p })
  check(readall(p) == before, "old file replaced by a failed plot")
  check(listdir(d) == "x.svg", "temporaries left: %s", listdir(d))
  os.execute('rm -rf "' .. d .. '"')
end)

test("a missing directory: the error names the requested file, not a temporary", function()
  local d = tmpdir()
  for _, ext in ipairs { "png", "svg" } do
    local p = d .. "/nodir/x." .. ext
    local e = fails("^plot.curves: cannot write '" .. p:gsub("%p", "%%%0") .. "': No such file or directory$", plot.curves,
                    { curves = { { x = { 1, 2 }, y = { 1, 2 } } }, file = p })
    check(not e:find(".tmp", 1, true), "the message names the temporary: %s", e)
  end
  check(listdir(d) == "", "left in the directory: %s", listdir(d))
  os.execute('rm -rf "' .. d .. '"')
end)

test("option errors", function()
  fails("plot.curves: option 'file' must end in %.png or %.svg %(got 'a%.pdf'%)", plot.curves,
        { curves = { { x = { 1 }, y = { 1 } } }, file = "a.pdf" })
  fails("plot.curves: unknown option 'tilte' %(did you mean 'title'%?%)", plot.curves, { tilte = "x" })
  fails("plot.curves: curve 1: x has 2 values but y has 1", plot.curves, { curves = { { x = { 1, 2 }, y = { 1 } } } })
  fails("option 'size' must be {width, height}", plot.curves, { curves = { { x = { 1 }, y = { 1 } } }, size = { 1, 1 } })
  fails("option 'style' must be 'lines', 'linespoints' or 'points'", plot.curves, { curves = { { x = { 1 }, y = { 1 } } }, style = "bars" })
end)

test("missing gnuplot: a clear error, in process and with PATH lacking it", function()
  local saved = plot.gnuplot
  plot.gnuplot = "vrsh-no-such-gnuplot"
  local ok, err = pcall(plot.curves, { curves = { { x = { 1 }, y = { 1 } } }, print = false })
  plot.gnuplot = saved
  check(not ok and err:find("plot.curves: gnuplot not found", 1, true) and err:find("gnuplot%-nox"), "got %s", tostring(err))
  -- the whole program with a PATH that has no gnuplot: an error message and status 1, no crash
  local vrsh = os.getenv("VRSH") or "./vrsh"
  local errf = tmpname(".err")
  local chunk = 'local ok, e = pcall(plot.curves, {curves = {{x = {1}, y = {1}}}}); print(ok, e)'
  local p = io.popen("PATH=/nonexistent " .. vrsh .. " -q -e '" .. chunk .. "' 2>" .. errf)
  local out = p:read("a"); local _, _, code = p:close()
  check(code == 0 and out:find("^false\t.*plot.curves: gnuplot not found"), "status %s, output %q, stderr %q", tostring(code), out, readall(errf) or "")
  p = io.popen("PATH=/nonexistent " .. vrsh .. " -q -e 'plot.curves{curves = {{x = {1}, y = {1}}}}' 2>" .. errf)
  out = p:read("a"); _, _, code = p:close()
  check(code == 1 and (readall(errf) or ""):find("gnuplot not found"), "uncaught: status %s, stderr %q", tostring(code), readall(errf) or "")
end)

if type(simulate) == "function" and type(truck) == "table" and type(road) == "table" and road.iso8608 then
  test("series of a real result: wheel forces of axles 1-4 as PNG", function()
    local res = simulate(truck.new(), road.iso8608 { class = "C", length = 120, dx = 0.05 }, { speed = 72 })
    local p = tmpname(".png")
    plot.series(res, { "F1L", "F2L", "F3L", "F4L" }, { t0 = 3, t1 = 5, file = p, size = { 400, 300 } })
    local s = readall(p)
    check(s and s:sub(1, 8) == "\137PNG\r\n\26\n" and be32(s, 17) == 400 and be32(s, 21) == 300, "PNG 400x300")
    -- forces in kN: the axis tics are tens (static loads about 51 and 75 kN), never N
    local txt = plot.series(res, { "F1L", "F2L" }, { t0 = 3, t1 = 5, print = false, size = { 70, 20 } })
    check(txt:find("time %(s%)") and txt:find(" [4-9]0 ") and not txt:find("%d%d%d%d") and not txt:find("e%+0"),
          "kN axis:\n%s", txt)
  end)
end

test("text plots: curves marked by their group, no value returned, y labels from the vehicle's names", function()
  local rows = {}
  for _, c in ipairs { "B", "C", "D" } do
    for v = 10, 50, 20 do rows[#rows + 1] = { class = c, speed = v, dlc = ({ B = 0.1, C = 0.2, D = 0.4 })[c] + v / 1000 } end
  end
  local txt = plot.curves { rows = rows, x = "speed", y = "dlc", by = "class", size = { 70, 20 }, print = false }
  -- the key shows each curve with its marker: class B with B, not gnuplot's A for the first curve
  for _, c in ipairs { "B", "C", "D" } do
    check(txt:find("class " .. c .. " [^%w\n]*" .. c .. "[^%w\n]*\n"), "class %s not marked %s:\n%s", c, c, txt)
  end
  check(not txt:find("class B [^%w\n]*A"), "class B marked A:\n%s", txt)
  -- groups whose first characters clash are numbered
  local r2 = { { g = "low", x = 1, y = 1 }, { g = "low", x = 2, y = 2 }, { g = "lower", x = 1, y = 2 }, { g = "lower", x = 2, y = 3 } }
  local t2 = plot.curves { rows = r2, x = "x", y = "y", by = "g", size = { 60, 16 }, print = false }
  check(t2:find("g low [^%w\n]*1[^%w\n]*\n") and t2:find("g lower [^%w\n]*2[^%w\n]*\n"), "numbered markers:\n%s", t2)
  -- printed: the call returns nothing, so the session prints no "nil" after it
  local path = tmpname(".txt")
  local cmd = string.format("%s -q -e 'print(select(\"#\", plot.curves{curves = {{x = {1, 2}, y = {1, 2}}}, size = {40, 10}}))' > %s",
    os.getenv("VRSH") or "./vrsh", path)
  check(os.execute(cmd), "%s failed", cmd)
  local out = assert(io.open(path)):read("a")
  check(out:match("\n0\n$"), "plot.curves printed returns values:\n%s", out)
  -- a real result: the y label comes from what the columns are, for any vehicle
  local res = simulate(truck.new("rigid2"), road.iso8608 { length = 60 }, { speed = 50 })
  local svg = tmpname(".svg")
  plot.series(res, { "D" .. res.suspension[1].name }, { file = svg })
  check(io.open(svg):read("a"):find("suspension compression (m)", 1, true), "no compression label")
  plot.series(res, { "body.z", "F" .. res.wheels[1].name }, { file = svg })
  local s = io.open(svg):read("a")
  check(s:find("bounce (m), wheel force (kN)", 1, true), "mixed columns: both units in the label")
end)

test("plot.series refuses an unknown option", function()
  local res = { series = function() return { 0, 1 } end }
  fails("plot.series: unknown option 'xlable' %(did you mean 'xlabel'%?%)", plot.series, res, { "F1L" }, { xlable = "s" })
end)

test("a list of files: the same plot in each, all or none", function()
  local d = tmpdir()
  local png, svg = d .. "/k.png", d .. "/k.svg"
  local r = plot.curves { rows = rows, x = "speed", y = "kdmin", by = "class", file = { png, svg }, size = { 320, 200 } }
  check(type(r) == "table" and r[1] == png and r[2] == svg, "returns the paths in order")
  local p, s = readall(png), readall(svg)
  check(p and p:sub(1, 8) == "\137PNG\r\n\26\n" and be32(p, 17) == 320 and be32(p, 21) == 200, "the PNG, 320x200")
  -- the SVG is the one a single-file call draws (the same script but for the terminal)
  local one = d .. "/one.svg"
  plot.curves { rows = rows, x = "speed", y = "kdmin", by = "class", file = one, size = { 320, 200 } }
  check(s and s == readall(one), "the SVG equals a single call's")
  os.remove(one)
  -- a list of one gives a list of one
  local r1 = plot.curves { rows = rows, x = "speed", y = "kdmin", file = { svg } }
  check(type(r1) == "table" and #r1 == 1 and r1[1] == svg, "a list of one")
  -- one bad name: no file replaced, no temporary left, the error names the file
  local before = readall(png)
  local ok, err = pcall(plot.curves, { rows = rows, x = "speed", y = "kdmin", file = { png, d .. "/no/such/dir/k.svg" } })
  check(not ok and err:find("cannot write '" .. d .. "/no/such/dir/k.svg'", 1, true), "error: %s", tostring(err))
  check(readall(png) == before and listdir(d) == "k.png k.svg", "nothing replaced, no temporaries: %s", listdir(d))
  -- gnuplot failing on every output: the old files stay
  fails("plot.curves: gnuplot failed", plot.curves, { curves = { { x = { 1, 2 }, y = { 0 / 0, 0 / 0 } } }, file = { png, svg } })
  check(readall(png) == before and listdir(d) == "k.png k.svg", "old files kept: %s", listdir(d))
  fails("option 'file' is an empty list", plot.curves, { rows = rows, x = "speed", y = "kdmin", file = {} })
  fails("names '" .. png:gsub("%p", "%%%0") .. "' twice", plot.curves, { rows = rows, x = "speed", y = "kdmin", file = { png, png } })
  fails("must end in %.png or %.svg %(got 'k%.pdf'%)", plot.curves, { rows = rows, x = "speed", y = "kdmin", file = { png, "k.pdf" } })
  fails("plot.frf: option 'file' must be a file name", plot.frf, { truck.new(), speed = 72, file = { png } })
  os.execute('rm -rf "' .. d .. '"')
end)

test("wait = false: drawn in the background, put in place by p:wait(), the same bytes", function()
  local d = tmpdir()
  local png, svg, one = d .. "/k.png", d .. "/k.svg", d .. "/one.svg"
  local o = { rows = rows, x = "speed", y = "kdmin", by = "class", size = { 320, 200 } }
  local function with(t) local c = {} for k, v in pairs(o) do c[k] = v end for k, v in pairs(t) do c[k] = v end return c end
  local p = plot.curves(with { file = { png, svg }, wait = false })
  check(readall(png) == nil and readall(svg) == nil, "no file in place before p:wait()")
  local r = p:wait()
  check(type(r) == "table" and r[1] == png and r[2] == svg, "p:wait() returns the list")
  check(p:wait()[2] == svg, "a second wait returns the same")
  plot.curves(with { file = one })
  check(readall(svg) == readall(one), "the SVG equals a waiting call's")
  check(listdir(d) == "k.png k.svg one.svg", "no temporaries left: %s", listdir(d))
  local q = plot.curves(with { file = png, wait = false })
  check(q:wait() == png, "one file: p:wait() returns its name")
  -- errors come from p:wait(), and again from a second wait; the old files stay
  local before = readall(png)
  local bad = plot.curves { curves = { { x = { 1, 2 }, y = { 0 / 0, 0 / 0 } } }, file = { png, svg }, wait = false }
  fails("^plot.curves: gnuplot failed", bad.wait, bad)
  fails("^plot.curves: gnuplot failed", bad.wait, bad)
  check(readall(png) == before and listdir(d) == "k.png k.svg one.svg", "old files kept: %s", listdir(d))
  fails("plotjob:wait: a pending plot expected", p.wait, {})
  fails("plot.curves: option 'wait' must be a boolean %(got string%)", plot.curves, with { file = png, wait = "no" })
  fails("plot.curves: option 'wait = false' needs 'file'", plot.curves, with { wait = false })
  -- a pending plot dropped without p:wait() is still drawn, and leaves no temporary
  local e = tmpdir()
  plot.curves(with { file = e .. "/dropped.png", wait = false })
  collectgarbage(); collectgarbage()
  check(listdir(e) == "dropped.png" and readall(e .. "/dropped.png"), "a dropped plot: %s", listdir(e))
  os.execute('rm -rf "' .. d .. '" "' .. e .. '"')
end)
