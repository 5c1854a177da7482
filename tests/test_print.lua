-- test_print.lua — the pretty printer (vrsh.pp / pp), which the session uses
-- for every value it prints.
local pp = vrsh.pp

test("numbers: integers, floats as Lua writes them, 14 significant digits", function()
  local cases = {
    { 42, "42" }, { -7, "-7" }, { 1.0, "1.0" }, { -0.5, "-0.5" }, { 1e100, "1e+100" },
    { 1 / 3, "0.33333333333333" }, { 2 ^ 53, "9.007199254741e+15" }, { 1e6, "1000000.0" },
    { math.huge, "inf" }, { -math.huge, "-inf" }, { math.maxinteger, "9223372036854775807" },
  }
  for _, c in ipairs(cases) do
    check(pp(c[1]) == c[2], "pp(%s) = %s, expected %s", tostring(c[1]), pp(c[1]), c[2])
  end
  check(pp(0 / 0):find("nan"), "nan printed as %s", pp(0 / 0))
  -- what is printed reads back as the same number to 14 digits
  for _, x in ipairs { math.pi, 6.02214076e23, 1.602176634e-19, 123456.789 } do
    near(tonumber(pp(x)), x, 1e-13, 0, "read back " .. pp(x))
  end
end)

test("strings are quoted with escapes", function()
  check(pp("abc") == '"abc"', "got %s", pp("abc"))
  check(pp('a"b\\c\n\t\0') == '"a\\"b\\\\c\\n\\t\\0"', "got %s", pp('a"b\\c\n\t\0'))
  check(load("return " .. pp('x"\n\\\1y'))() == 'x"\n\\\1y', "quoted string does not read back")
end)

test("tables: one line when short, keys sorted, array part first", function()
  check(pp({}) == "{}", "empty: %s", pp({}))
  check(pp({ 1, 2, 3 }) == "{1, 2, 3}", "array: %s", pp({ 1, 2, 3 }))
  local got = pp({ 3, z = 1, a = 2, [10] = 4, [1.5] = 5, ["not id"] = 6, ["end"] = 7 })
  check(got == '{3, [1.5] = 5, [10] = 4, a = 2, ["end"] = 7, ["not id"] = 6, z = 1}', "got %s", got)
  check(pp({ x = { y = { true, false } } }) == "{x = {y = {true, false}}}", "nested: %s", pp({ x = { y = { true, false } } }))
end)

test("tables: long ones indented, one entry a line, arrays filled", function()
  local t = { name = string.rep("n", 30), params = { KT = 1, CT = 2 }, list = {} }
  for i = 1, 30 do t.list[i] = i end
  local got = pp(t)
  local want = table.concat({
    "{",
    "  list = {",
    "    1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,",
    "    22, 23, 24, 25, 26, 27, 28, 29, 30",
    "  },",
    '  name = "' .. string.rep("n", 30) .. '",',
    "  params = {CT = 2, KT = 1}",
    "}" }, "\n")
  check(got == want, "got\n%s\nwant\n%s", got, want)
  for line in got:gmatch("[^\n]+") do check(#line <= 78, "line longer than 78: %s", line) end
  -- the rendering is Lua that reads back as an equal table
  local back = load("return " .. got)()
  check(back.params.CT == 2 and #back.list == 30 and back.list[30] == 30, "does not read back")
end)

test("depth and item limits, with counts of what is hidden", function()
  local deep = { a = { b = { c = { d = { e = { f = 1 } } } } } }
  check(pp(deep) == "{a = {b = {c = {d = {...} (1 item)}}}}", "default depth 4: %s", pp(deep))
  check(pp(deep, { depth = 1 }) == "{a = {...} (1 item)}", "depth 1: %s", pp(deep, { depth = 1 }))
  check(pp(deep, { depth = 0 }) == "{...} (1 item)", "depth 0: %s", pp(deep, { depth = 0 }))
  local big = {}
  for i = 1, 100 do big[i] = i end
  local s = pp({ big })
  check(s:find("%.%.%. %(60 more%)\n  }\n}$"), "item limit 40 in a nested table: %s", s)
  check(not s:find("41"), "item 41 shown: %s", s)
  check(pp(big, { items = 3 }) == "{1, 2, 3, ... (97 more)}", "items 3: %s", pp(big, { items = 3 }))
  fails("vrsh.pp: option 'depth' must be an integer from 0 to 100 %(got %-1%)", pp, {}, { depth = -1 })
  fails("vrsh.pp: option 'items' must be an integer", pp, {}, { items = 1.5 })
end)

test("cycles are marked, shared tables are not", function()
  local t = { 1 }
  t.self = t
  local s = pp(t)
  check(s:match("^{1, self = <cycle: 0x%x+>}$"), "got %s", s)
  local shared = { 1 }
  check(pp({ shared, shared }) == "{{1}, {1}}", "shared: %s", pp({ shared, shared }))
  local a, b = {}, {}
  a.b, b.a = b, a
  check(pp(a):match("^{b = {a = <cycle: 0x%x+>}}$"), "mutual: %s", pp(a))
end)

test("__tostring is used; a failing one does not break printing", function()
  local obj = setmetatable({}, { __tostring = function() return "OBJ<1>" end })
  check(pp(obj) == "OBJ<1>", "got %s", pp(obj))
  check(pp({ obj }) == "{OBJ<1>}", "inside a table: %s", pp({ obj }))
  local bad = setmetatable({}, { __tostring = function() error("no way") end })
  local s = pp({ bad })
  check(s:find("<table: __tostring failed: .*no way>"), "got %s", s)
  check(pp(io.stdout):match("^file %(0x%x+%)$"), "userdata: %s", pp(io.stdout))
end)

test("functions show where they were defined", function()
  local function f() end
  check(pp(f):match("^function: .*test_print%.lua:%d+$"), "Lua function: %s", pp(f))
  check(pp(print):match("^function: builtin: 0x%x+$"), "C function: %s", pp(print))
end)

test("__index, __pairs and __len are not called while printing", function()
  local calls = 0
  local t = setmetatable({ x = 1 }, {
    __index = function() calls = calls + 1 end,
    __pairs = function() calls = calls + 1; return next, {}, nil end,
    __len = function() calls = calls + 1; return 99 end,
  })
  check(pp(t) == "{x = 1}", "got %s", pp(t))
  check(calls == 0, "%d metamethod calls", calls)
end)

test("pp prints each value on its own line", function()
  -- pp writes to the C stdout; run a child vrsh to capture it
  local path = tmpname(".txt")
  local cmd = string.format("%s -q -e 'pp(1, \"a\", {2})' > %s", os.getenv("VRSH") or "./vrsh", path)
  check(os.execute(cmd), "running %s failed", cmd)
  local out = assert(io.open(path)):read("a")
  check(out == '1\n"a"\n{2}\n', "got %q", out)
end)

test("a flat table at the top is shown whole, its entries filling lines", function()
  local big, rec = {}, {}
  for i = 1, 1000 do big[i] = i / 4 end
  for i = 1, 80 do rec["p" .. i] = i end
  local s = pp(big)
  local back = load("return " .. s)()
  check(#back == 1000 and back[1000] == 250 and back[3] == 0.75, "the whole array does not read back")
  local r = pp(rec)
  check(not r:find("more"), "a record of 80 numbers is cut: %s", r)
  local lines = select(2, r:gsub("\n", "")) + 1
  check(lines < 80 / 3, "%d lines for 80 short entries: they do not fill lines\n%s", lines, r)
  for line in r:gmatch("[^\n]+") do check(#line <= 78, "line longer than 78: %s", line) end
  local back2 = load("return " .. r)()
  for i = 1, 80 do check(back2["p" .. i] == i, "p%d lost", i) end
  -- a truck's parameters: every one of them
  local p = truck.new():params()
  local text, n = pp(p), 0
  for k in pairs(p) do n = n + 1; check(text:find(k .. " = ", 1, true), "parameter %s not shown", k) end
  check(n >= 57, "only %d parameters", n)
end)

test("a list of records at the top is a text table; columns from rows.columns", function()
  local rows = { columns = { "speed", "dlc" } }
  for i = 1, 3 do rows[i] = { speed = 10 * i, dlc = i / 8, kdmin = 1 - i / 8, label = "r" .. i } end
  local s = pp(rows)
  local want = report.table(rows, { "speed", "dlc" })
  check(s:sub(1, #want) == want, "not report.table's text:\n%s\nwant\n%s", s, want)
  check(s:find("(3 rows; 2 of 4 columns shown: report.print(_, report.columns(_, true)) shows all)", 1, true),
    "no note of the hidden columns: %s", s)
  -- without rows.columns: every field, sorted, and no note
  local plain = { { b = 1, a = "x" }, { a = "y", b = 2.5 } }
  check(pp(plain) == (report.table(plain):gsub("\n$", "")), "plain records: %s", pp(plain))
  -- not records: printed as tables as before
  check(pp({ { 1, 2 }, { 3, 4 } }) == "{{1, 2}, {3, 4}}", "arrays of arrays: %s", pp({ { 1, 2 }, { 3, 4 } }))
  check(pp({ { a = { 1 } } }) == "{{a = {1}}}", "a record holding a table: %s", pp({ { a = { 1 } } }))
  check(pp({ { a = 1 }, x = 2 }) == "{{a = 1}, x = 2}", "a list with other keys: %s", pp({ { a = 1 }, x = 2 }))
  -- nested, a list of records keeps the usual form
  check(pp({ list = plain }):find("^{\n?%s*list = {"), "nested: %s", pp({ list = plain }))
end)

test("a result's tables print as the data: res.axles as a table in axle order", function()
  local res = simulate(truck.new(), road.iso8608 { length = 100 }, { speed = 60 })
  local s = pp(res.axles)
  local head = s:match("^[^\n]+")
  check(head:find("^name +axle +Fs +dlc +kdmin +kdmax +kdmax_peak +nu +kd_p05 +kd_p95 +liftoff$"), "header %s", head)
  check(select(2, s:gsub("\n", "")) == 6, "header, rule, 5 axles: %s", s)
  check(s:find("\n2 +2 +74954 +" .. report.table({ { x = res.axles[2].dlc } }, { "x" }):match("([%d.]+)\n$")),
    "axle 2's DLC not shown as report.table would: %s", s)
  local one = pp(res.axles[2])
  check(one:find("dlc = " .. pp(res.axles[2].dlc), 1, true), "a record: %s", one)
end)

test("vrsh.pp refuses an unknown option", function()
  fails("vrsh.pp: unknown option 'dpth' %(did you mean depth%?%)", vrsh.pp, {}, { dpth = 1 })
end)
