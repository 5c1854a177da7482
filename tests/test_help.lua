-- test_help.lua — help(): the manual pages parsed into entries, the roff
-- rendered as text, the lookups by name and by value, and "did you mean".
local H = require("vrsh.help")

-- a test-only page using every construct the manuals use
local FIXTURE = [[
.\" a comment line
.TH FIXTURE 7 "December 2026" "vrsh" "test"
.SH NAME
fixture \- a page for the help tests
.SH WIDGETS
Widgets are made with
.BR widget.new ;
see also
.IR nothing (1).
.SS "widget.new([params])"
Make a widget.
.I params
is a table:
.TP
.B mass
kg, \fBmust\fP be > 0 \(em the default is 1\-2 kg.
.TP
.BR width " (m)"
default 0.5
.PP
Example:
.RS
.nf
w = widget.new{mass = 2}
  indented line
.fi
.RE
.IP \(bu 2
first bullet
.IP \(bu 2
second bullet
.SS widget:scale(f)
Scale a widget by \fIf\fR\(mu.
.SS widget:mass()
The mass in kg.
.SH GADGETS
.SS gadget.scale(g)
Scale a gadget.
.SS fixture_fn(x)
A global function, documented.
.SS Notes on gadgets
A subsection, found by its title.
]]

local function text_of(topic) return (assert(H.text(topic))) end

test("entries are parsed by the first word of .SS", function()
  H.use_pages { FIXTURE }
  local t = text_of("widget.new")
  check(t:match("^widget%.new%(%[params%]%)"), "title line: %s", t)
  check(t:find("(widgets, page1)", 1, true), "section named: %s", t)
  check(text_of("widget:scale"):find("Scale a widget by f\u{d7}.", 1, true), "widget:scale: %s", text_of("widget:scale"))
  check(text_of("fixture_fn"):find("A global function, documented.", 1, true), "fixture_fn")
  H.reset()
end)

test("roff is rendered: fonts, escapes, .TP, .RS/.nf, .IP", function()
  H.use_pages { FIXTURE }
  local t = text_of("widget.new")
  local want = table.concat({
    "widget.new([params])    (widgets, page1)",
    "    Make a widget. params is a table:",
    "",
    "    mass",
    "        kg, must be > 0 \u{2014} the default is 1-2 kg.",
    "",
    "    width (m)",
    "        default 0.5",
    "",
    "    Example:",
    "        w = widget.new{mass = 2}",
    "          indented line",
    "",
    "    \u{2022} first bullet",
    "",
    "    \u{2022} second bullet" }, "\n")
  check(t == want, "got\n%s\nwant\n%s", t, want)
  H.reset()
end)

test("long text is filled to 78 columns", function()
  local words = {}
  for i = 1, 200 do words[i] = "word" .. i end
  local lines = H.render({ table.concat(words, " ") }, 4)
  check(#lines > 5, "only %d lines", #lines)
  local all = {}
  for _, l in ipairs(lines) do
    check(#l <= 78 and l:sub(1, 4) == "    " and l:sub(5, 5) ~= " ", "bad line %q", l)
    for w in l:gmatch("%S+") do all[#all + 1] = w end
  end
  check(table.concat(all, " ") == table.concat(words, " "), "words lost or reordered")
end)

test("lookups: ':' for '.', unique last names, sections, prefixes", function()
  H.use_pages { FIXTURE }
  check(text_of("widget.scale"):match("^widget:scale"), "widget.scale -> widget:scale")
  check(text_of("mass"):match("^widget:mass"), "unique last name 'mass'")
  local amb = text_of("scale")
  check(amb:find("ambiguous") and amb:find("widget:scale") and amb:find("gadget.scale"), "scale: %s", amb)
  check(text_of("gadgets"):match("^GADGETS"), "section by title")
  check(text_of("widget"):match("^WIDGETS"), "section by a word (plural)")
  local s = text_of("widgets")
  check(s:find("Entries") and s:find("widget:mass"), "section lists its entries: %s", s)
  check(text_of("notes"):find("A subsection, found by its title.", 1, true), "subsection")
  local topics = text_of(nil)
  check(topics:find("WIDGETS\n  widget.new  widget:scale  widget:mass", 1, true), "topics: %s", topics)
  H.reset()
end)

test("unknown topics say 'did you mean'", function()
  H.use_pages { FIXTURE }
  local t, err = H.text("widget.nwe")
  check(t == nil and err:find("^no help for 'widget.nwe'; did you mean widget.new"), "got %s", tostring(err))
  t, err = H.text("zzzzzz")
  check(t == nil and err == "no help for 'zzzzzz'  (help() lists the topics)", "got %s", tostring(err))
  H.reset()
end)

test("help(value): functions are found through globals and vrsh metatables", function()
  H.use_pages { FIXTURE }
  fixture_fn = function() end
  widget = { new = function() end }
  local reg = debug.getregistry()
  local methods = { scale = function() end }
  reg["vrsh.widget"] = { __index = methods, __name = "vrsh.widget" }
  check(text_of(fixture_fn):match("^fixture_fn%(x%)"), "global function")
  check(text_of(widget.new):match("^widget%.new"), "table field")
  check(text_of(methods.scale):match("^widget:scale"), "method of a registered metatable")
  -- a type whose __index is a function lists its methods in __methods
  local mass = function() end
  reg["vrsh.widget"].__methods = { mass = mass }
  check(text_of(mass):match("^widget:mass"), "method listed in __methods")
  local obj = setmetatable({}, reg["vrsh.widget"])
  check(text_of(obj):match("^WIDGETS"), "an object shows its type's section")
  local t, err = H.text(function() end)
  check(t == nil and err:find("not one of vrsh's named functions"), "anonymous: %s", tostring(err))
  t, err = H.text(print)
  check(t == nil and err:find("no help for 'print'"), "print: %s", tostring(err))
  reg["vrsh.widget"], fixture_fn, widget = nil, nil, nil
  H.reset()
end)

test("the embedded manuals: every entry renders, help() lists them", function()
  H.reset()
  local topics = text_of(nil)
  check(topics:find("LUA FUNCTIONS OF THE SESSION", 1, true), "vrsh.1 not indexed")
  local n = 0
  for _, page in ipairs { "man/vrsh-lua.7", "man/vrsh.1" } do
    local src = assert(vrsh.embedded(page), page .. " not embedded")
    for title in src:gmatch("\n%.SS ([^\n]+)") do
      local name = title:gsub('"', ""):match("^[%w_.:]+")
      if name and not title:match('^"?%u') then
        local t = text_of(name)
        check(#t > #name + 10, "entry %s renders empty", name)
        check(not t:find("\\f") and not t:find("\\%("), "roff left in %s: %s", name, t)
        n = n + 1
      end
    end
  end
  check(n >= 6, "only %d entries", n)
  check(text_of(pp):match("^pp%(%.%.%.%)"), "help(pp)")
  check(text_of(vrsh.complete):match("^vrsh%.complete%(text%)"), "help(vrsh.complete)")
  check(text_of(help):match("^help%(%[topic%]%)"), "help(help)")
end)

test("help text and the man page are the same words", function()
  local ok = os.execute("command -v groff >/dev/null 2>&1")
  if not ok then print("PASS skipped: groff missing (the comparison needs it)"); return end
  local out = tmpname(".txt")
  assert(os.execute("groff -man -Tascii -P-cbou -rHY=0 -rLL=300n man/vrsh.1 > " .. out .. " 2>/dev/null"))
  local man = assert(io.open(out)):read("a")
  local function words(s)
    local w = {}
    for x in s:gmatch("%w+") do w[#w + 1] = x end
    return table.concat(w, " ")
  end
  local cmp = 0
  for _, name in ipairs { "vrsh.complete", "vrsh.pp", "help", "interrupting", "keys" } do
    local t = text_of(name)
    local body = t:gsub("^[^\n]*\n", "")             -- the title line has our section note
    local w = words(body)
    check(#w > 40, "%s: short text", name)
    check(words(man):find(w, 1, true), "help %s differs from the man page:\n%s", name, w)
    cmp = cmp + 1
  end
  check(cmp == 5, "compared %d", cmp)
end)

test("the index shows whole titles; any unique word or prefix of a title finds it", function()
  H.reset()
  local topics = text_of(nil)
  local ex = topics:match("\nEXAMPLES[^\n]*\n(.-)\n\n") or topics:match("\nEXAMPLES[^\n]*\n(.-)$")
  check(ex, "no EXAMPLES in the index:\n%s", topics)
  local src = assert(vrsh.embedded("man/vrsh-lua.7"))
  local examples = src:match("\n%.SH EXAMPLES\n(.-)\n%.SH ")
  local titles = {}
  for t in examples:gmatch('\n%.SS "?([^"\n]+)"?') do titles[#titles + 1] = t end
  check(#titles >= 5, "only %d examples", #titles)
  local flat = ex:gsub("%s+", " ")
  for _, t in ipairs(titles) do
    check(flat:find(t, 1, true), "the index lacks the whole title '%s':\n%s", t, ex)
    check(text_of(t):sub(1, #t) == t, "help '%s' does not show it", t)
    -- each word of the title that no other title has (any case), and its prefix
    for w in t:gmatch("%w+") do
      local lw, unique = w:lower(), true
      for _, o in ipairs(titles) do
        if o ~= t then for ow in o:lower():gmatch("%w+") do if ow:sub(1, #lw) == lw then unique = false end end end
      end
      -- (entries, glossary terms and section titles come first: "sweep" is SWEEPS ...)
      local first = H.text(lw) or ""
      local other = first:sub(1, #t) ~= t and (first:match("^%S+ +%(glossary") or first:match("^[%u%s,'%-]+  %(")
                                                or first:match("^[%a_][%w_]*[.:]"))
      if unique and #lw >= 4 and not other then
        local got = text_of(lw)
        check(got:sub(1, #t) == t or got:find("ambiguous", 1, true), "help '%s' gives\n%s\nnot '%s'", lw, got:sub(1, 200), t)
        local pre = lw:sub(1, #lw - 1)
        if #pre >= 3 then
          local g2 = text_of(pre)
          check(g2:sub(1, #t) == t or g2:find(t, 1, true), "prefix '%s' does not find '%s': %s", pre, t, g2:sub(1, 200))
        end
      end
    end
  end
  check(text_of("multiplier"):match("^A multiplier sweep"), "help 'multiplier'")
  local a = text_of("a")
  for _, t in ipairs(titles) do
    if t:match("^A ") then check(a:find(t, 1, true), "help 'a' does not list '%s':\n%s", t, a) end
  end
  local s = text_of("examples")
  for _, t in ipairs(titles) do check(s:gsub("%s+", " "):find(t, 1, true), "help 'examples' does not list '%s'", t) end
end)

test("the glossary: help on a term gives its meaning, unit and formula, in any case", function()
  H.reset()
  local src = assert(vrsh.embedded("man/vrsh-lua.7"))
  local gl = assert(src:match("\n%.SH GLOSSARY\n(.-)\n%.SH "), "no GLOSSARY section")
  local n = 0
  for tag in gl:gmatch("\n%.TP\n%.B?R? ?([^\n]+)") do
    for w in tag:gsub('"', ""):gmatch("[%w_]+") do
      local t = text_of(w)
      check(t:find("(glossary", 1, true) and #t > #w + 30, "term %s: %s", w, t)
      n = n + 1
    end
  end
  check(n >= 20, "only %d terms", n)
  check(text_of("dlc"):find("RMS(F - Fs)/Fs", 1, true), "dlc's formula")
  check(text_of("nu"):find("1 + 6", 1, true) and text_of("DLC"):match("^dlc"), "nu's formula; DLC")
  check(text_of("kdmin"):find("min(F)/Fs", 1, true), "kdmin")
  for _, term in ipairs { "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "liftoff", "aw", "vdv", "IRI", "Gd0" } do
    check(text_of(term):find("(glossary", 1, true), "%s is not in the glossary", term)
  end
end)

test("help on a parameter name: value, unit and meaning in every vehicle that has it", function()
  H.reset()
  local t = text_of("KT2")
  check(t:find("the paper's truck", 1, true) and t:find("N/m", 1, true), "KT2: %s", t)
  near(tonumber(t:match("the paper's truck %(truck%.new%(%)%): ([%d.e+]+) N/m")), truck.new().KT2, 1e-5, 0, "KT2 value")
  -- every parameter of every vehicle, with the value the vehicle really has
  local checked = 0
  for _, v in ipairs(truck.library()) do
    local tr = truck.new(v.name)
    for name, value in pairs(tr:params()) do
      if name ~= "l5" then
        local text = text_of(name)
        local who = v.name == "quynh2011" and "the paper's truck (truck.new())" or ('truck.new("' .. v.name .. '")')
        local line = text:gsub("\n%s+", " "):match(who:gsub("%p", "%%%0") .. ": ([^,]+),")
        check(line, "help '%s' lacks %s:\n%s", name, who, text)
        near(tonumber(line:match("^(%S+)")), value, 1e-5, 1e-12, v.name .. "." .. name)
        checked = checked + 1
      end
    end
  end
  check(checked > 150, "only %d parameters checked", checked)
  check(text_of("kt2"):match("^KT2"), "any case")
end)

test("help.names: what completes after help \"", function()
  H.reset()
  local set = {}
  for _, n in ipairs(H.names()) do set[n] = true end
  for _, n in ipairs { "simulate", "truck.new", "truck:scale", "dlc", "KT2", "a single run", "examples", "glossary" } do
    check(set[n], "help.names lacks %s", n)
  end
end)
