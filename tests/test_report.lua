-- test_report.lua — text tables, CSV and JSON of result tables (lua/report.lua).
-- CSV and JSON are read back by independent parsers written here.
local report = require "vrsh.report"
-- the lazy globals' metatables, taken before anything touches the globals
local lazy_mt = {}
for _, n in ipairs { "report", "plot", "sweep" } do lazy_mt[n] = getmetatable(rawget(_G, n)) end

local function readall(p) local f = assert(io.open(p, "rb")); local s = f:read("a"); f:close(); return s end
local function files_in(dir)
  local list, p = {}, io.popen('ls -A "' .. dir .. '"')
  for l in p:lines() do list[#list + 1] = l end
  p:close()
  return list
end
local function tmpdir()
  local d = tmpname(".d"); assert(os.execute('mkdir -p "' .. d .. '"'))
  return d
end

-- RFC 4180 reader: a list of records, each a list of field strings
local function parse_csv(s)
  local recs, rec, field, i, n = {}, {}, {}, 1, #s
  while i <= n do
    local c = s:sub(i, i)
    if c == '"' and #field == 0 then
      local j = i + 1
      while true do
        local q = assert(s:find('"', j, true), "unterminated quote")
        if s:sub(q + 1, q + 1) == '"' then field[#field + 1] = s:sub(j, q); j = q + 2
        else field[#field + 1] = s:sub(j, q - 1); i = q + 1; break end
      end
    elseif c == "," then rec[#rec + 1] = table.concat(field); field = {}; i = i + 1
    elseif c == "\n" then rec[#rec + 1] = table.concat(field); field = {}; recs[#recs + 1] = rec; rec = {}; i = i + 1
    else field[#field + 1] = c; i = i + 1 end
  end
  assert(#rec == 0 and #field == 0, "CSV does not end with a newline")
  return recs
end

-- strict JSON reader (RFC 8259): returns the value, json null as the sentinel NULL
local NULL = setmetatable({}, { __name = "null" })
local function parse_json(s)
  local pos = 1
  local function ws() pos = s:find("[^ \t\r\n]", pos) or #s + 1 end
  local function err(m) error(string.format("JSON: %s at byte %d", m, pos), 0) end
  local value
  local function str()
    pos = pos + 1
    local out = {}
    while true do
      local c = s:sub(pos, pos)
      if c == "" then err("unterminated string") end
      if c == '"' then pos = pos + 1; return table.concat(out) end
      if c:byte() < 32 then err("raw control character in string") end
      if c == "\\" then
        local e = s:sub(pos + 1, pos + 1)
        local map = { ['"'] = '"', ["\\"] = "\\", ["/"] = "/", b = "\b", f = "\f", n = "\n", r = "\r", t = "\t" }
        if map[e] then out[#out + 1] = map[e]; pos = pos + 2
        elseif e == "u" then
          local h = s:sub(pos + 2, pos + 5)
          if not h:match("^%x%x%x%x$") then err("bad \\u escape") end
          out[#out + 1] = utf8.char(tonumber(h, 16)); pos = pos + 6
        else err("bad escape \\" .. e) end
      else out[#out + 1] = c; pos = pos + 1 end
    end
  end
  function value()
    ws()
    local c = s:sub(pos, pos)
    if c == "{" then
      local t = {}; pos = pos + 1; ws()
      if s:sub(pos, pos) == "}" then pos = pos + 1; return t end
      while true do
        ws(); if s:sub(pos, pos) ~= '"' then err("object key expected") end
        local k = str(); ws()
        if s:sub(pos, pos) ~= ":" then err("':' expected") end
        pos = pos + 1; t[k] = value(); ws()
        local d = s:sub(pos, pos); pos = pos + 1
        if d == "}" then return t elseif d ~= "," then err("',' or '}' expected") end
      end
    elseif c == "[" then
      local t = {}; pos = pos + 1; ws()
      if s:sub(pos, pos) == "]" then pos = pos + 1; return t end
      while true do
        t[#t + 1] = value(); ws()
        local d = s:sub(pos, pos); pos = pos + 1
        if d == "]" then return t elseif d ~= "," then err("',' or ']' expected") end
      end
    elseif c == '"' then return str()
    elseif s:find("^true", pos) then pos = pos + 4; return true
    elseif s:find("^false", pos) then pos = pos + 5; return false
    elseif s:find("^null", pos) then pos = pos + 4; return NULL
    else
      local num = s:match("^-?%d+%.?%d*[eE]?[-+]?%d*", pos)
      if not num or not s:match("^-?0[%.eE]", pos) and s:match("^-?0%d", pos) then err("bad value") end
      if not num:match("^-?%d+$") and not num:match("^-?%d+%.%d+$") and not num:match("^-?%d+%.?%d*[eE][-+]?%d+$") then
        err("bad number " .. num)
      end
      pos = pos + #num
      return math.tointeger(tonumber(num)) or tonumber(num)
    end
  end
  local v = value(); ws()
  if pos <= #s then err("trailing characters") end
  return v
end

local rows = {
  { class = "C", speed = 72, kdmin = 0.1 + 0.2, note = 'say "hi", then\nleave' },
  { class = "D", speed = 10, kdmin = 1 / 3, note = "  padded " },
  { class = "E", speed = 120, kdmin = 0 / 0, note = "" },
  { class = "F", speed = 5e-324, kdmin = math.huge, note = "x" },
  { class = "G", speed = -math.huge, kdmin = -0.0, note = "y" },
}

test("table aligns columns and formats numbers", function()
  local s = report.table(rows, { "class", "speed", { "kdmin", title = "kd min", fmt = "%.3f" } }, { title = "Demo" })
  local lines = {}
  for l in s:gmatch("([^\n]*)\n") do lines[#lines + 1] = l end
  check(#lines == 2 + 1 + #rows, "expected %d lines, got %d:\n%s", 3 + #rows, #lines, s)
  check(lines[1] == "Demo", "title line: %q", lines[1])
  check(lines[2]:match("^class%s+speed%s+kd min$"), "header: %q", lines[2])
  check(lines[3]:match("^%-+  %-+  %-+$"), "rule: %q", lines[3])
  -- every data line as long as the rule (right-aligned last column), columns at the rule's offsets
  local w1 = #lines[3]:match("^%-+")
  for i = 4, #lines do
    check(#lines[i] == #lines[3], "line %d width %d, rule %d: %q", i, #lines[i], #lines[3], lines[i])
    check(lines[i]:sub(w1 + 1, w1 + 2) == "  ", "column gap on line %d: %q", i, lines[i])
  end
  check(lines[4]:match("^C%s+72%s+0%.300$"), "row 1: %q", lines[4])
  check(lines[6]:match("nan$"), "NaN: %q", lines[6])
  check(lines[7]:match("inf$") and not lines[7]:match("%-inf$"), "inf: %q", lines[7])
  check(lines[8]:match("%-inf%s+%-0%.000$"), "-inf/-0: %q", lines[8])
end)

test("table infers sorted columns, readable numbers, positional rows", function()
  local s = report.table({ { b = 51307.3, a = 0.000123456, c = 1234567.5 } })
  local head, rule, row = s:match("^(.-)\n(.-)\n(.-)\n$")
  check(head:match("^%s*a%s+b%s+c$"), "header %q", head)
  check(row:match("^0%.0001235%s+51307%s+1234568$") or row:match("^0%.0001235%s+51307%s+1%.235e%+06$"), "row %q", row)
  local t = report.table({ { 1, "x" }, { 22, "yy" } }, { "n", "s" })
  check(t == " n  s\n--  --\n 1  x\n22  yy\n", "positional table: %q", t)
  local u = report.table({ { 1.5, "±0.2" }, { 22, "x" } }, { "ν", "δ (±)" })
  check(u == "  ν  δ (±)\n---  -----\n1.5  ±0.2\n 22  x\n", "UTF-8 widths: %q", u)
  local d = report.table({ { v = 2 / 3 } }, nil, { digits = 8 })
  check(d:match("0%.66666667"), "digits option: %q", d)
end)

test("csv round-trips every value exactly", function()
  local p = tmpname(".csv")
  check(report.csv(rows, p, { "class", "speed", "kdmin", "note" }) == p, "returns the path")
  local recs = parse_csv(readall(p))
  check(#recs == #rows + 1, "%d records", #recs)
  check(table.concat(recs[1], "|") == "class|speed|kdmin|note", "header %s", table.concat(recs[1], "|"))
  for i, r in ipairs(rows) do
    local rec = recs[i + 1]
    check(rec[1] == r.class, "class %s", rec[1])
    local sp, kd = tonumber(rec[2]), tonumber(rec[3])
    check(sp == r.speed or r.speed == -math.huge and rec[2] == "-inf", "speed %s -> %s", tostring(r.speed), rec[2])
    if r.kdmin ~= r.kdmin then check(rec[3] == "nan", "nan written as %q", rec[3])
    elseif r.kdmin == math.huge then check(rec[3] == "inf", "inf written as %q", rec[3])
    else check(kd == r.kdmin and ((1 / r.kdmin < 0) == (rec[3]:sub(1, 1) == "-")), "kdmin %.17g -> %s", r.kdmin, rec[3]) end
    check(rec[4] == r.note, "note %q -> %q", r.note, rec[4])
  end
  check(recs[2][3] == "0.30000000000000004" and recs[3][2] == "10", "shortest forms: %s %s", recs[2][3], recs[3][2])
  check(report.csv(rows, { "class" }) == "class\nC\nD\nE\nF\nG\n", "CSV text without a path")
  -- default columns: the display columns first, then all the other data
  local rt = { { b = 1, a = 2, z = 3, t = {} }, columns = { "z", "b" } }
  check(report.csv(rt) == "z,b,a\n3,1,2\n", "csv columns: %q", report.csv(rt))
  check(report.table(rt):match("^z  b\n"), "table shows rows.columns only")
end)

test("json is valid, escaped and exact", function()
  local weird = 'q"b\\s/\b\f\n\r\t\1\31\127 é ' .. "\255\254"
  local v = { rows = rows, s = weird, empty = {}, flags = { true, false }, n = 12345678901234, big = 1e300, tiny = 2.5e-310 }
  local p = tmpname(".json")
  report.json(v, p)
  local text = readall(p)
  check(not text:find("[%z\1-\9\11-\31]"), "raw control characters in the JSON")
  local back = parse_json(text)
  check(back.s == weird:gsub("\255\254", utf8.char(255, 254)), "string escaped: %q", back.s)
  check(back.n == 12345678901234 and math.type(back.n) == "integer", "integer")
  check(back.big == 1e300 and back.tiny == 2.5e-310, "extreme floats %s %s", tostring(back.big), tostring(back.tiny))
  check(#back.empty == 0 and back.flags[1] == true and back.flags[2] == false, "arrays")
  for i, r in ipairs(rows) do
    local b = back.rows[i]
    check(b.class == r.class and b.note == r.note, "row %d strings", i)
    if r.kdmin ~= r.kdmin or math.abs(r.kdmin) == math.huge then check(b.kdmin == NULL, "row %d non-finite -> null", i)
    else check(b.kdmin == r.kdmin, "row %d kdmin %.17g vs %s", i, r.kdmin, tostring(b.kdmin)) end
  end
  check(back.rows[4].speed == 5e-324, "denormal round-trip")
  check(report.json({ 1, 2, { a = "x" } }, { indent = 0 }) == '[1,2,{"a":"x"}]\n', "compact form")
  check(report.json({ b = 1, a = 2, [3] = 0 }, { indent = 0 }) == '{"3":0,"a":2,"b":1}\n', "sorted keys, numeric key")
  check(report.json({ { a = 1 }, { a = 2 }, columns = { "a" } }, { indent = 0 }) == '[{"a":1},{"a":2}]\n',
        "a row table with columns is an array")
end)

test("json errors name the place", function()
  local c = { a = {} }; c.a.b = c
  fails("report.json: cycle at value%.a%.b", report.json, c)
  fails("cannot encode a function at value%.f", report.json, { f = print })
  fails("has a boolean key", report.json, { [true] = 1 })
  fails("option 'indent' must be an integer in 0%.%.16 %(got %-1%)", report.json, {}, { indent = -1 })
end)

test("writes are atomic: errors leave the old file and no temporaries", function()
  local d = tmpdir()
  local p = d .. "/out.json"
  report.json({ ok = 1 }, p)
  local before = readall(p)
  local c = {}; c[1] = c
  fails("cycle", report.json, c, p)
  check(readall(p) == before, "old contents kept after an encoding error")
  -- the message names the requested path, not the temporary beside it
  fails("report.csv: cannot write '" .. d:gsub("%p", "%%%0") .. "/nodir/x.csv': No such file or directory$",
        report.csv, rows, d .. "/nodir/x.csv")
  fails("report.write: cannot write '" .. d:gsub("%p", "%%%0") .. "/nodir/r.txt': No such file or directory$",
        report.write, d .. "/nodir/r.txt", "text")
  -- a directory in the way: the rename fails, the temporary must be removed
  assert(os.execute('mkdir "' .. d .. '/sub.csv"'))
  fails("report.csv: cannot write", report.csv, rows, d .. "/sub.csv")
  local names = files_in(d)
  table.sort(names)
  check(table.concat(names, " ") == "out.json sub.csv", "directory holds: %s", table.concat(names, " "))
  os.execute('rm -rf "' .. d .. '"')
end)

test("argument errors", function()
  fails("report.table: argument 'rows' must be a list of rows %(got string%)", report.table, "x")
  fails("report.csv: row 2 must be a table %(got number%)", report.csv, { {}, 5 })
  fails("report.table: column 1 must be a name", report.table, { {} }, { true })
  fails("option 'digits' must be an integer in 1%.%.17", report.table, { {} }, nil, { digits = 0 })
  fails("report.write: argument 'path' must be a file name", report.write, nil, "x")
end)

test("lazy globals: __complete lists exactly the modules' names", function()
  for n, mt in pairs(lazy_mt) do
    check(mt and type(mt.__complete) == "table", "%s: no __complete on the untouched global", n)
    local want = {}
    for k in pairs(require("vrsh." .. n)) do want[#want + 1] = k end
    table.sort(want)
    local got = {}
    for i, k in ipairs(mt.__complete) do got[i] = k end
    table.sort(got)
    check(table.concat(got, " ") == table.concat(want, " "), "%s: __complete %s, module %s", n,
          table.concat(got, " "), table.concat(want, " "))
  end
end)

test("globals report/plot/sweep load their modules on first use", function()
  local early = plot
  check(type(report.csv) == "function" and rawequal(report, require "vrsh.report"), "report global")
  check(type(early.curves) == "function" and rawequal(plot, require "vrsh.plot"), "plot global replaced by the module")
  local keys = {}
  for k in pairs(early) do keys[#keys + 1] = k end
  check(#keys >= 3, "pairs through the early proxy sees the module (%d keys)", #keys)
end)

if type(simulate) == "function" and type(truck) == "table" and type(road) == "table" and road.iso8608 then
  test("json of a simulation result: every factor exact", function()
    local res = simulate(truck.new(), road.iso8608 { class = "C", length = 120, dx = 0.05 }, { speed = 72, record = false })
    local back = parse_json(report.json(res))
    check(#back.wheels == 10 and #back.axles == 5 and #back.suspension == 6, "shape")
    for a = 1, 5 do
      for _, m in ipairs { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" } do
        check(back.axles[a][m] == res.axles[a][m], "axle %d %s: %s vs %.17g", a, m, tostring(back.axles[a][m]), res.axles[a][m])
      end
    end
    check(back.speed == res.speed and back.duration == res.duration, "speed/duration")
    check(back.wheels[3].name == "2L", "wheel names")
  end)
end

test("manual: an entry for every function of report, plot, sweep and simulate_batch", function()
  local page = vrsh and vrsh.embedded and vrsh.embedded("man/vrsh-lua.7")
  if not page then local f = assert(io.open("man/vrsh-lua.7")); page = f:read("a"); f:close() end
  local entries = {}
  for name in page:gmatch("\n%.SS \"?([%w_.:]+)") do entries[name] = true end
  local missing = {}
  for _, mod in ipairs { "report", "plot", "sweep" } do
    for k, v in pairs(require("vrsh." .. mod)) do
      if type(v) == "function" and not entries[mod .. "." .. k] then missing[#missing + 1] = mod .. "." .. k end
    end
  end
  if not entries.simulate_batch then missing[#missing + 1] = "simulate_batch" end
  for _, n in ipairs { "plot.gnuplot", "sweep.metrics" } do if not entries[n] then missing[#missing + 1] = n end end
  table.sort(missing)
  check(#missing == 0, "no manual entry for: %s", table.concat(missing, ", "))
end)

test("report.table and report.json refuse unknown options", function()
  fails("report.table: unknown option 'titel' %(options: title digits%)", report.table, { { a = 1 } }, { "a" }, { titel = "x" })
  fails("report.table: unknown option 'digit'", report.table, { { a = 1 } }, { digit = 3 })
  fails("report.json: unknown option 'indnet' %(options: indent%)", report.json, {}, nil, { indnet = 0 })
end)

test("a column list with other keys is refused (an options table in its place)", function()
  fails("report.csv: argument 'columns' must be a list of column names %(got a table with the key 'bogus'%)",
    report.csv, { { a = 1 } }, nil, { bogus = 1 })
  fails("report.table: argument 'columns' must be a list", report.table, { { a = 1 } }, { "a", x = 1 })
end)

test("report.json of a result: its fields, the ride comfort of its points among them", function()
  local res = simulate(truck.new(), road.iso8608 { length = 60 }, { speed = 50, points = { "seat" } })
  local j = report.json(res, { indent = 0 })
  check(j:find('"cover":"road"', 1, true) and j:find('"warmup":' .. report.number(res.warmup), 1, true), "cover, warmup")
  check(j:find('"points":[{', 1, true) and j:find('"aw":' .. report.number(res.points[1].aw), 1, true), "points: %s", j:sub(1, 300))
end)

test("vrsh.shortest (report.number's C form) equals the Lua form on awkward numbers", function()
  local function lua_shortest(v)   -- report.lua's definition, written out again
    if math.type(v) == "integer" then return string.format("%d", v) end
    if v ~= v then return "nan" end
    if v == math.huge then return "inf" elseif v == -math.huge then return "-inf" end
    for p = 15, 16 do
      local s = string.format("%." .. p .. "g", v)
      if tonumber(s) == v then return s end
    end
    return string.format("%.17g", v)
  end
  local xs = { 0.0, -0.0, 1, -7, math.maxinteger, math.mininteger, 0.1, 1 / 3, 2 / 3, 1e300, -1e-300, 5e-324,
    2.2250738585072014e-308, 1.7976931348623157e308, 0 / 0, math.huge, -math.huge, 123456789012345678.0,
    0.30000000000000004, 37.48123456789, 1e15, 1e16, 1e17, 2 ^ 53, 2 ^ 53 + 1.0 }
  local seed = 12345
  for _ = 1, 20000 do           -- a fixed pseudo-random sample over many magnitudes
    seed = (seed * 1103515245 + 12345) % 2147483648
    local m = seed / 2147483648
    seed = (seed * 1103515245 + 12345) % 2147483648
    xs[#xs + 1] = (m - 0.5) * 10 ^ (seed % 40 - 20)
  end
  for i, v in ipairs(xs) do
    local c, l = vrsh.shortest(v), lua_shortest(v)
    check(c == l, "value %d: vrsh.shortest %s, Lua %s", i, c, l)
    check(report.number(v) == l, "report.number(%s)", l)
  end
  check(vrsh.shortest(-0.0) == "-0" and vrsh.shortest(3) == "3" and vrsh.shortest(0.1) == "0.1", "plain cases")
  fails("^vrsh.shortest: argument must be a number %(got string%)", vrsh.shortest, "1")
end)
