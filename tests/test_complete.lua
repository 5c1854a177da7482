-- test_complete.lua — the session's TAB completion, through vrsh.complete,
-- which returns exactly the candidates readline is offered.
local complete = vrsh.complete

local function same(got, want, what)
  local g, w = table.concat(got, " "), table.concat(want, " ")
  check(g == w, "%s: got {%s}, expected {%s}", what, g, w)
end

-- the names a table really has that start with prefix, sorted: an
-- independent listing to compare with
local function names_with(t, prefix, head)
  local out = {}
  for k in next, t do
    if type(k) == "string" and k:match("^[%a_][%w_]*$") and k:sub(1, #prefix) == prefix then
      out[#out + 1] = head .. k
    end
  end
  table.sort(out)
  return out
end

test("fields of library tables", function()
  same(complete("string.fo"), { "string.format" }, "string.fo")
  same(complete("math."), names_with(math, "", "math."), "math.")
  same(complete("table.c"), { "table.concat" }, "table.c")
  same(complete("nosuch.x"), {}, "unknown table")
  same(complete("math.pi.x"), {}, "field of a number")
end)

test("globals and keywords", function()
  local want = names_with(_G, "pr", "")
  same(complete("pr"), want, "pr")
  check(#want >= 1 and want[1] == "print", "print not a global?")
  same(complete("whi"), { "while" }, "keyword")
  local r = complete("re")
  local set = {}
  for _, n in ipairs(r) do set[n] = true end
  check(set["repeat"] and set["return"] and set["require"], "re -> %s", table.concat(r, " "))
end)

test("methods through the metatable's __index table", function()
  S = "text"
  same(complete("S:up"), { "S:upper" }, "string method")
  same(complete("io.stdout:wr"), { "io.stdout:write" }, "file method")
  local base = setmetatable({ scale = function() end, size = 3 }, { __index = { scale2 = print } })
  Obj = setmetatable({ own = function() end, x = 1 }, { __index = base })
  same(complete("Obj.s"), { "Obj.scale", "Obj.scale2", "Obj.size" }, "fields along the chain")
  same(complete("Obj:"), { "Obj:own", "Obj:scale", "Obj:scale2" }, "methods are functions only")
  same(complete("Obj:x.y"), {}, "a:b.c is not a path")
  S, Obj = nil, nil
end)

test("no metamethod or user code runs", function()
  local calls = 0
  local function count() calls = calls + 1 end
  local mt = {
    __index = function() count() end, __pairs = function() count(); return next, {} end,
    __len = count, __tostring = function() count(); return "" end, __eq = count,
    __call = count, __concat = count,
  }
  P = setmetatable({ a1 = 1 }, mt)
  Q = setmetatable({}, { __index = setmetatable({}, { __index = function() count() end }) })
  same(complete("P.a"), { "P.a1" }, "raw fields")
  same(complete("P.zz."), {}, "through a function __index")
  same(complete("Q.k"), {}, "chain ending in a function")
  same(complete("P:"), {}, "methods")
  check(calls == 0, "%d metamethod calls during completion", calls)
  P, Q = nil, nil
end)

test("__complete lists names an __index function hides (truck parameters)", function()
  local calls = 0
  local mt = { __index = function() calls = calls + 1 end, __complete = { "KT", "KS", "CT", "mass" } }
  T = setmetatable({}, mt)
  same(complete("T.K"), { "T.KS", "T.KT" }, "T.K")
  same(complete("T.m"), { "T.mass" }, "T.m")
  -- after ':' the type's __methods; without them, the __complete names
  same(complete("T:K"), { "T:KS", "T:KT" }, "no __methods: __complete after ':'")
  mt.__methods = { "scale", "static" }
  same(complete("T:K"), {}, "parameters are not methods")
  same(complete("T:s"), { "T:scale", "T:static" }, "__methods after ':'")
  same(complete("T.s"), {}, "__methods are not offered after '.' unless in __complete")
  mt.__methods = { scale = print, static = print }
  same(complete("T:s"), { "T:scale", "T:static" }, "__methods as a map name -> function")
  -- userdata get the same treatment through their metatable
  local u = io.stdout
  local umt = getmetatable(u)
  rawset(umt, "__complete", { "alpha", "beta" })
  U = u
  local got = complete("U.al")
  rawset(umt, "__complete", nil)
  same(got, { "U.alpha" }, "userdata __complete")
  check(calls == 0, "__index was called %d times", calls)
  T, U = nil, nil
  -- the real truck binding, once it provides __complete
  if type(truck) == "table" and type(truck.new) == "function" then
    local ok, t = pcall(truck.new)
    local tmt = ok and debug.getmetatable(t)
    if tmt and type(rawget(tmt, "__complete")) == "table" then
      TT = t
      local c = complete("TT.")
      check(#c >= #rawget(tmt, "__complete"), "truck completion lists %d names", #c)
      local kt = complete("TT.KT")
      check(#kt >= 5 and kt[1] == "TT.KT1", "TT.KT -> %s", table.concat(kt, " "))
      same(complete("TT:sca"), { "TT:scale" }, "truck method")
      TT = nil
    end
  end
end)

test("vrsh's own names", function()
  same(complete("vrsh.comp"), { "vrsh.complete" }, "vrsh.comp")
  same(complete("hel"), { "help" }, "help")
  check(type(complete) == "function", "vrsh.complete missing")
  fails("vrsh.complete: text must be a string %(got nil%)", complete, nil)
end)

test("index expressions: res.axles[2].<TAB> and res.wheels[\"...\"]", function()
  R = simulate(truck.new(), road.iso8608 { length = 60 }, { speed = 50 })
  same(complete("R.axles[2].d"), { "R.axles[2].dlc" }, "R.axles[2].d")
  local all = complete("R.axles[2].")
  check(#all == 11 and all[1] == "R.axles[2].Fs", "R.axles[2].: %s", table.concat(all, " "))
  same(complete("x = R.wheels[3].si"), { "R.wheels[3].side" }, "in an assignment")
  Tbl = { list = { { alpha = 1 } }, ["k k"] = { beta = 2 } }
  same(complete('Tbl["k k"].be'), { 'Tbl["k k"].beta' }, "a string key")
  same(complete("Tbl.list[1].al"), { "Tbl.list[1].alpha" }, "an integer key")
  same(complete("Tbl.list[9].al"), {}, "a missing index")
  same(complete("R.axles[2]"), {}, "no separator after the index")
  R, Tbl = nil, nil
end)

test("option names in an options table, by the function and argument", function()
  T, RD = truck.new(), road.iso8608 { length = 100 }
  same(complete("simulate(T, RD, {sp"), { "speed" }, "simulate's 3rd argument")
  same(complete("simulate(T, RD, {speed = 72, rec"), { "record" }, "after another option")
  same(complete("road.iso8608{cl"), { "class" }, "a table call")
  same(complete("RD:psd{se"), { "segment" }, "a road's method")
  same(complete("sweep.run{spe"), { "speeds" }, "a lazy module's function")
  same(complete("x = {sp"), complete("sp"), "a table that is no argument: globals")
  same(complete("simulate(T, RD, {speed = spe"), complete("spe"), "a value: globals")
  T, RD = nil, nil
end)

test("strings: help topics, a result's columns, library vehicles; other strings are file names", function()
  R = simulate(truck.new(), road.iso8608 { length = 60 }, { speed = 50 })
  same(complete('help "simulate_b'), { "simulate_batch" }, "help topic")
  same(complete('help("truck.li'), { "truck.library" }, "help( topic")
  same(complete('R:series("F2'), { "F2L", "F2R" }, "columns")
  same(complete("R:psd('bogie2."), { "bogie2.phi", "bogie2.theta", "bogie2.z" }, "columns after ' (psd)")
  same(complete('truck.new("rig'), { "rigid2", "rigid3" }, "vehicles")
  same(complete('road.load("/tmp/x'), {}, "a file name: readline's")
  same(complete('x = "-- not a comment'), {}, "a string")
  same(complete('-- help "sim'), {}, "a comment")
  R = nil
end)

-- the names listed for completion are options the functions know: each one
-- given alone (with a value no option accepts) is not an "unknown option"
test("vrsh.options: every name is an option of its function", function()
  local rd = road.iso8608 { length = 100 }
  local res = simulate(truck.new(), rd, { speed = 50 })
  local bad = "\1bad"
  local calls = {
    simulate = function(o) return simulate(truck.new(), rd, o) end,
    simulate_batch = function(o) return simulate_batch({}, o) end,
    ["road.load"] = function(o) return road.load("/nonexistent/x.csv", o) end,
    ["road:save"] = function(o) return rd:save("/nonexistent/x.csv", o) end,
    ["result:psd"] = function(o) return res:psd("F1L", o) end,
    ["plot.series"] = function(o) o.print = false; return plot.series(res, "F1L", o) end,
    ["report.table"] = function(o) return report.table({ { a = 1 } }, { "a" }, o) end,
    ["report.print"] = function(o) return report.table({ { a = 1 } }, { "a" }, o) end,
    ["report.json"] = function(o) return report.json({}, nil, o) end,
    ["vrsh.pp"] = function(o) return vrsh.pp({}, o) end,
  }
  local n = 0
  for fname, args in pairs(vrsh.options) do
    for _, names in pairs(args) do
      for _, name in ipairs(names) do
        local call = calls[fname]
        if not call then
          local obj, meth = fname:match("^(%a+):(%a+)$")
          if obj == "road" then call = function(o) return rd[meth](rd, o) end
          else
            local mod, f = fname:match("^([%a_]+)%.([%a_%d]+)$")
            call = function(o) return _G[mod][f](o) end
          end
        end
        local ok, err = pcall(call, { [name] = bad })
        check(ok or not tostring(err):find("unknown option '" .. name .. "'", 1, true), "%s does not know option %s: %s",
          fname, name, tostring(err))
        n = n + 1
      end
    end
  end
  check(n > 100, "only %d option names", n)
  -- where a function lists its options in the error, the lists agree
  for _, f in ipairs { "simulate", "simulate_batch" } do
    local ok, err = pcall(calls[f], { ["\1nosuch"] = 1 })
    local listed = tostring(err):match("%(options: ([^)]+)%)")
    check(listed, "%s: no list in %s", f, tostring(err))
    local want = {}
    for w in listed:gmatch("%S+") do want[#want + 1] = w end
    local got = vrsh.options[f][f == "simulate" and 3 or 2]
    table.sort(want); local g = { table.unpack(got) }; table.sort(g)
    check(table.concat(g, " ") == table.concat(want, " "), "%s: completion offers %s, the function knows %s", f,
      table.concat(g, " "), table.concat(want, " "))
  end
end)
