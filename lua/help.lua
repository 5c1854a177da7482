-- help.lua — the session's help(), read from the manual pages compiled into
-- the binary (man/vrsh-lua.7 for the Lua API, man/vrsh.1 for the command and
-- the session), so the man pages and help() can never disagree.
-- An entry is a .SS line whose first word is the Lua name (truck.new,
-- truck:scale, simulate); its text runs to the next .SS or .SH.  Sections
-- (.SH) are topics too.  The roff is rendered to plain text here.
local M = {}

local PAGES = { "man/vrsh-lua.7", "man/vrsh.1", "man/vrsh-model.7" }
local WIDTH = 78

---------------------------------------------------------------- roff text --

local glyphs = {
  em = "\u{2014}", en = "\u{2013}", hy = "-", aq = "'", dq = '"', lq = "\u{201c}",
  rq = "\u{201d}", oq = "\u{2018}", cq = "\u{2019}", mu = "\u{d7}", de = "\u{b0}",
  ["+-"] = "\u{b1}", ["<="] = "\u{2264}", [">="] = "\u{2265}", ["->"] = "\u{2192}",
  ["<-"] = "\u{2190}", ["*m"] = "\u{3bc}", ["*a"] = "\u{3b1}", ["*b"] = "\u{3b2}",
  ["*w"] = "\u{3c9}", ["*p"] = "\u{3c0}", ["*s"] = "\u{3c3}", ["*z"] = "\u{3b6}",
  ["*D"] = "\u{394}", bu = "\u{2022}", ti = "~", ha = "^", rs = "\\", sl = "/",
  ["!="] = "\u{2260}", ["~~"] = "\u{2248}", ["~="] = "\u{2245}", sq = "\u{b2}",
  ["12"] = "\u{bd}", co = "\u{a9}", ["sc"] = "\u{a7}", ["bv"] = "|", ["ba"] = "|",
}
local named = { ["-"] = "-", e = "\\", ["\\"] = "\\", ["&"] = "", ["|"] = "",
  ["^"] = "", ["~"] = " ", [" "] = " ", ["0"] = " ", c = "", ["%"] = "", [","] = "",
  ["/"] = "", ["'"] = "'", ["`"] = "`", ["."] = "." }

-- inline escapes to plain text (fonts dropped, glyphs mapped, comments cut)
local function inline(s)
  s = s:gsub('\\".*$', "")
  local out, i, n = {}, 1, #s
  while i <= n do
    local c = s:sub(i, i)
    if c ~= "\\" then
      out[#out + 1] = c; i = i + 1
    else
      local d = s:sub(i + 1, i + 1)
      if d == "f" then                         -- \fB \fI \fR \fP \f(CW \f[BI]
        local e = s:sub(i + 2, i + 2)
        if e == "(" then i = i + 5 elseif e == "[" then i = (s:find("]", i, true) or n) + 1 else i = i + 3 end
      elseif d == "(" then                     -- \(xx
        local g = s:sub(i + 2, i + 3)
        out[#out + 1] = glyphs[g] or g; i = i + 4
      elseif d == "[" then                     -- \[xx]
        local e = s:find("]", i, true) or n
        local g = s:sub(i + 2, e - 1)
        out[#out + 1] = glyphs[g] or g; i = e + 1
      elseif d == "s" then                     -- \s+1 \s-1 \s0
        local _, e = s:find("^[+-]?%d", i + 2)
        i = (e or i + 1) + 1
      elseif d == "*" then                     -- \*(xx strings: drop
        i = i + (s:sub(i + 2, i + 2) == "(" and 5 or 3)
      elseif named[d] then
        out[#out + 1] = named[d]; i = i + 2
      else
        out[#out + 1] = d; i = i + 2
      end
    end
  end
  return table.concat(out)
end

-- macro arguments, with "double quoted" words
local function args(s)
  local t, i = {}, 1
  while true do
    i = s:find("%S", i)
    if not i then break end
    if s:sub(i, i) == '"' then
      local j, buf = i + 1, {}
      while j <= #s do
        local c = s:sub(j, j)
        if c == '"' then
          if s:sub(j + 1, j + 1) == '"' then buf[#buf + 1] = '"'; j = j + 2 else break end
        else buf[#buf + 1] = c; j = j + 1 end
      end
      t[#t + 1] = table.concat(buf); i = j + 1
    else
      local j = i                                  -- "\ " does not end a word
      while j <= #s and not s:sub(j, j):match("%s") do j = j + (s:sub(j, j) == "\\" and 2 or 1) end
      t[#t + 1] = s:sub(i, j - 1); i = j
    end
  end
  return t
end

-- roff lines -> plain text lines, filled to width at the given indent
local function render(lines, indent, width)
  indent, width = indent or 0, width or WIDTH
  local out, words, fill = {}, {}, true
  local base, ind, rs = indent, indent, {}
  local pending_tag, tag_indent, tp_next = nil, nil, false
  local tp_width = 4                               -- the prevailing .TP indent

  local function emit(line) out[#out + 1] = line end
  local function blank() if #out > 0 and out[#out] ~= "" then emit("") end end
  local function flush()
    if #words == 0 then
      if pending_tag then emit(string.rep(" ", tag_indent) .. pending_tag); pending_tag = nil end
      return
    end
    local line, cur = {}, 0
    local first_ind = ind
    local lead = ""
    if pending_tag then
      local tl = utf8.len(pending_tag) or #pending_tag
      if tag_indent + tl < ind then
        lead = string.rep(" ", tag_indent) .. pending_tag .. string.rep(" ", ind - tag_indent - tl)
        first_ind = nil
      else
        emit(string.rep(" ", tag_indent) .. pending_tag)
      end
      pending_tag = nil
    end
    local function put()
      emit((first_ind and string.rep(" ", first_ind) or lead) .. table.concat(line, " "))
      first_ind, line, cur = ind, {}, 0
    end
    for _, w in ipairs(words) do
      local wl = utf8.len(w) or #w
      if cur > 0 and cur + 1 + wl > width - ind then put() end
      line[#line + 1] = w
      cur = cur + (cur > 0 and 1 or 0) + wl
    end
    if #line > 0 then put() end
    words = {}
  end
  local function text(s)
    s = inline(s)
    if fill then
      for w in s:gmatch("%S+") do words[#words + 1] = w end
      -- a sentence end gets its own space in roff; keep one here
    else
      emit(string.rep(" ", ind) .. s)
    end
  end

  for _, raw in ipairs(lines) do
    local ctl, rest = raw:match("^[.'][ \t]*(%S+)[ \t]*(.*)$")
    if raw:match("^[.']%s*\\\"") or raw == "." then
      -- comment or empty request
    elseif ctl then
      local a = args(rest)
      if ctl == "PP" or ctl == "LP" or ctl == "P" then
        flush(); blank(); ind = #rs > 0 and rs[#rs] or base; tp_width = 4
      elseif ctl == "TP" then
        flush(); blank(); tp_next = true
        tag_indent = #rs > 0 and rs[#rs] or base
        if tonumber(a[1]) then tp_width = math.max(2, math.floor(tonumber(a[1]))) end
        ind = tag_indent + tp_width
      elseif ctl == "IP" then
        flush(); blank()
        tag_indent = #rs > 0 and rs[#rs] or base
        ind = tag_indent + (tonumber(a[2]) and math.max(2, math.floor(tonumber(a[2]))) or 4)
        if a[1] and a[1] ~= "" then pending_tag = inline(a[1]) end
      elseif ctl == "RS" then
        flush(); rs[#rs + 1] = (#rs > 0 and rs[#rs] or base) + 4; ind = rs[#rs]
      elseif ctl == "RE" then
        flush(); rs[#rs] = nil; ind = #rs > 0 and rs[#rs] or base
      elseif ctl == "nf" or ctl == "EX" then
        flush(); fill = false
      elseif ctl == "fi" or ctl == "EE" then
        fill = true
      elseif ctl == "br" then
        flush()
      elseif ctl == "sp" then
        flush(); emit("")
      elseif ctl == "B" or ctl == "I" or ctl == "SM" or ctl == "SB" then
        if tp_next then tp_next = false; pending_tag = inline(table.concat(a, " "))
        elseif #a > 0 then text(table.concat(a, " ")) end
      elseif #ctl == 2 and ctl:match("^[BIR][BIR]$") then   -- .BR .IR .RB ...
        local s = table.concat(a)
        if tp_next then tp_next = false; pending_tag = inline(s)
        else text(s) end
        goto continue
      elseif ctl == "UR" or ctl == "MT" then
        if a[1] then text(a[1]) end
      elseif ctl == "UE" or ctl == "ME" then
        if a[1] then text(a[1]) end
      end
    elseif raw == "" then
      flush(); blank()
    elseif tp_next then
      tp_next = false
      pending_tag = inline(raw)
    else
      if fill and raw:match("^%s") then flush() end
      text(raw)
    end
    ::continue::
  end
  flush()
  while out[#out] == "" do out[#out] = nil end
  return out
end
M.render = render

------------------------------------------------------------------ the index --

local index                                        -- built on first use

local function entry_name(title)
  local t = inline(args(title)[1] or "")
  return (t:match("^[%w_.:]+")) or t
end

local function parse(page, src)
  local lines = {}
  for l in (src .. "\n"):gmatch("(.-)\r?\n") do lines[#lines + 1] = l end
  local sections, entries = {}, {}
  local sec, cur
  for _, l in ipairs(lines) do
    local ctl, rest = l:match("^%.(S[SH])%s*(.*)$")
    if ctl == "SH" then
      sec = { title = inline(table.concat(args(rest), " ")), page = page, lines = {}, entries = {} }
      sections[#sections + 1] = sec
      cur = sec
    elseif ctl == "SS" and sec then
      local title = inline(table.concat(args(rest), " "))
      cur = { name = entry_name(rest), title = title, section = sec, page = page, lines = {} }
      if title:match("^%u") and not title:match("^[%w_]+[.:(]") then
        -- a subsection such as "Keys" in vrsh(1): a topic by its title
        cur.name = title:lower()
        cur.subsection = true
        sec.subsections = sec.subsections or {}
        sec.subsections[#sec.subsections + 1] = cur
      else
        sec.entries[#sec.entries + 1] = cur
        entries[#entries + 1] = cur
      end
    elseif cur then
      cur.lines[#cur.lines + 1] = l
    end
  end
  return sections, entries
end

-- the terms of a GLOSSARY section: each .TP item, its tag naming one or
-- more terms ("kd_p05, kd_p95"), its text up to the next item
local function add_glossary(sec)
  local lines, i = sec.lines, 1
  while i <= #lines do
    if lines[i]:match("^%.TP") and lines[i + 1] then
      local tagline = lines[i + 1]
      local ctl, rest = tagline:match("^%.(%a+)%s*(.*)$")
      local tag = inline(ctl and table.concat(args(rest), ctl:match("^[BIR][BIR]$") and "" or " ") or tagline)
      local body, j = {}, i + 2
      while j <= #lines and not lines[j]:match("^%.TP") and not lines[j]:match("^%.PP") do
        body[#body + 1] = lines[j]; j = j + 1
      end
      local term = { tag = tag, lines = body, section = sec, page = sec.page }
      for w in tag:gmatch("[^,%s]+") do
        if not index.terms[w] then index.terms[w] = term end
      end
      i = j
    else
      i = i + 1
    end
  end
end

-- add the sections and entries of one page to the index (the first entry of a name wins)
local function add_page(name, src)
  local secs, ents = parse(name, src)
  for _, s in ipairs(secs) do
    index.sections[#index.sections + 1] = s
    if s.title == "GLOSSARY" then add_glossary(s) end
  end
  for _, e in ipairs(ents) do
    index.entries[#index.entries + 1] = e
    if not index.byname[e.name] then index.byname[e.name] = e end
  end
end

local function build()
  if index then return index end
  index = { sections = {}, entries = {}, byname = {}, terms = {} }
  for _, page in ipairs(PAGES) do
    local src = vrsh.embedded(page)
    if src then add_page(page:match("[^/]+$"), src) end
  end
  return index
end

-- for tests: parse a page given as text instead of the embedded ones
function M.use_pages(texts)
  index = { sections = {}, entries = {}, byname = {}, terms = {} }
  for i, src in ipairs(texts) do add_page("page" .. i, src) end
end
function M.reset() index = nil end

------------------------------------------------------- values to their names --

-- every function reachable from the globals, the global tables and the
-- methods of vrsh's registered metatables, by a name like "truck.new" or
-- "truck:scale"; read with next/rawget only, so no user code runs
local function names_of(value)
  local idx, found = build(), {}
  local function consider(name, v)
    if rawequal(v, value) then found[#found + 1] = name end
  end
  local G = _G
  for k, v in next, G do
    if type(k) == "string" then
      consider(k, v)
      if type(v) == "table" and v ~= G and k ~= "package" and k ~= "_G" then
        for k2, v2 in next, v do
          if type(k2) == "string" then consider(k .. "." .. k2, v2) end
        end
      end
    end
  end
  local reg = debug.getregistry()
  for k, mt in next, reg do
    if type(k) == "string" and type(mt) == "table" then
      local obj = k:match("^vrsh%.([%w_]+)$")
      if obj then
        -- methods in an __index table, or listed as __methods = {name = f}
        -- by a type whose __index is a function
        local methods = rawget(mt, "__index")
        for _, t in ipairs { methods, rawget(mt, "__methods"), mt } do
          if type(t) == "table" then
            for k2, v2 in next, t do
              if type(k2) == "string" then consider(obj .. ":" .. k2, v2) end
            end
          end
        end
      end
    end
  end
  -- prefer a name that has an entry, then the shortest
  table.sort(found, function(a, b)
    local ea, eb = idx.byname[a] ~= nil, idx.byname[b] ~= nil
    if ea ~= eb then return ea end
    if #a ~= #b then return #a < #b end
    return a < b
  end)
  return found
end
M.names_of = names_of

------------------------------------------------------------- parameters --

-- every named vehicle parameter: the paper's truck (truck.parameters) and
-- each library vehicle (its data file, lua/vehicles/NAME.lua, compiled in):
-- params[name] = list of {vehicle =, value =, unit =, meaning =, source =, family =}
local params
local function parameters()
  if params then return params end
  params = {}
  local function add(name, p)
    params[name] = params[name] or {}
    local list = params[name]
    list[#list + 1] = p
  end
  local ok, tp = pcall(function() return truck.parameters() end)
  if ok and type(tp) == "table" then
    for _, p in ipairs(tp) do
      add(p.name, { vehicle = "quynh2011", value = p.value, unit = p.unit, meaning = p.meaning, source = p.source })
    end
  end
  for _, file in ipairs(vrsh.embedded()) do
    local vname = file:match("^lua/vehicles/([%w_]+)%.lua$")
    if vname then
      local chunk = load(vrsh.embedded(file), "=" .. file, "t", {})   -- data only: no globals
      local okd, d = pcall(chunk or error)
      if okd and type(d) == "table" and type(d.params) == "table" then
        local fam = {}
        for f, members in pairs(d.families or {}) do
          for _, m in ipairs(members) do fam[m] = f end
        end
        for _, p in ipairs(d.params) do
          add(p[1], { vehicle = vname, value = p[2], unit = p[3], meaning = p[4], source = p[5], family = fam[p[1]] })
        end
      end
    end
  end
  return params
end

local function show_parameter(name, list)
  local out = { name .. "    (vehicle parameter; t." .. name .. " reads it, t." .. name .. " = v sets it)" }
  table.sort(list, function(a, b)
    if (a.vehicle == "quynh2011") ~= (b.vehicle == "quynh2011") then return a.vehicle == "quynh2011" end
    return a.vehicle < b.vehicle
  end)
  for _, p in ipairs(list) do
    local v = type(p.value) == "number" and string.format("%.6g", p.value) or tostring(p.value)
    local unit = (p.unit and p.unit ~= "-" and p.unit ~= "") and (" " .. p.unit) or ""
    local who = p.vehicle == "quynh2011" and "the paper's truck (truck.new())" or ('truck.new("' .. p.vehicle .. '")')
    local line = string.format("%s: %s%s, %s", who, v, unit, p.meaning or "")
    if p.family then line = line .. "; family " .. p.family .. " (t:scale{" .. p.family .. " = f})" end
    if p.source and p.source ~= "" then line = line .. "; source: " .. p.source end
    local body = render({ line }, 4)
    out[#out + 1] = table.concat(body, "\n")
  end
  return table.concat(out, "\n")
end

--------------------------------------------------------------- the lookups --

local function heading(s) return s .. "\n" .. string.rep("-", utf8.len(s) or #s) end

local function show_entry(e)
  local body = render(e.lines, 4)
  return e.title .. "    (" .. e.section.title:lower() .. ", " .. e.page .. ")\n" .. table.concat(body, "\n")
end

local function show_term(t)
  local body = render(t.lines, 4)
  return t.tag .. "    (glossary, " .. t.page .. ")\n" .. table.concat(body, "\n")
end

local function columns(names, indent)
  local out, line = {}, string.rep(" ", indent)
  for _, n in ipairs(names) do
    if #line + #n + 2 > WIDTH and #line > indent then out[#out + 1] = line; line = string.rep(" ", indent) end
    line = line .. n .. "  "
  end
  if #line > indent then out[#out + 1] = line end
  return table.concat(out, "\n")
end

-- whole titles, separated by commas, filling lines
local function titles(list, indent)
  local out, line = {}, string.rep(" ", indent)
  for i, t in ipairs(list) do
    local item = t .. (i < #list and "," or "")
    if #line + #item + 1 > WIDTH and #line > indent then out[#out + 1] = line; line = string.rep(" ", indent) end
    line = line .. (#line > indent and " " or "") .. item
  end
  if #line > indent then out[#out + 1] = line end
  return table.concat(out, "\n")
end

local function show_section(s)
  local parts = { heading(s.title .. "  (" .. s.page .. ")") }
  local lines = s.lines
  if s.title == "GLOSSARY" then                    -- the introduction; the terms are listed below
    lines = {}
    for _, l in ipairs(s.lines) do if l:match("^%.TP") then break end lines[#lines + 1] = l end
  end
  local body = render(lines, 2)
  if #body > 0 then parts[#parts + 1] = table.concat(body, "\n") end
  if s.title == "GLOSSARY" then
    local tags, seen = {}, {}
    for _, t in pairs(build().terms) do if not seen[t] then seen[t] = true; tags[#tags + 1] = t.tag end end
    table.sort(tags, function(a, b) return a:lower() < b:lower() end)
    parts[#parts + 1] = "Terms (help \"term\"):\n" .. titles(tags, 2)
  end
  if s.subsections then
    local names = {}
    for _, e in ipairs(s.subsections) do names[#names + 1] = e.title end
    parts[#parts + 1] = "Topics (help \"title\", or any word of it):\n" .. titles(names, 2)
  end
  if #s.entries > 0 then
    local names = {}
    for _, e in ipairs(s.entries) do names[#names + 1] = e.name end
    parts[#parts + 1] = "Entries (help \"name\"):\n" .. columns(names, 2)
  end
  return table.concat(parts, "\n\n")
end

local function topics()
  local idx = build()
  local parts = { "vrsh help: help \"name\" or help(value) shows one entry; help \"section\" a section;\n"
                  .. "help \"dlc\" a term of the glossary (help \"glossary\"); help \"KT2\" a vehicle parameter.\n"
                  .. "The same text is in the manual: man vrsh-lua (the Lua API), man vrsh (the session)." }
  local others, seen = {}, {}
  for _, s in ipairs(idx.sections) do
    if #s.entries > 0 then
      local names = {}
      for _, e in ipairs(s.entries) do names[#names + 1] = e.name end
      parts[#parts + 1] = s.title .. "\n" .. columns(names, 2)
    elseif s.subsections then
      local names = {}
      for _, e in ipairs(s.subsections) do names[#names + 1] = e.title end
      parts[#parts + 1] = s.title .. " (help \"title\", or any word of it)\n" .. titles(names, 2)
    elseif #s.lines > 0 and s.title ~= "NAME" and s.title ~= "SEE ALSO" and not seen[s.title] then
      others[#others + 1] = s.title:lower()
      seen[s.title] = true
    end
  end
  if #others > 0 then
    parts[#parts + 1] = "Other topics (help \"topic\"):\n" .. columns(others, 2)
  end
  return table.concat(parts, "\n\n")
end

-- edit distance, for "did you mean" (the one sweep and plot suggest with)
local distance = require("vrsh.suggest").distance

local function suggestions(topic)
  local idx, scored = build(), {}
  local t = topic:lower()
  for _, e in ipairs(idx.entries) do
    local last = e.name:match("[^.:]+$") or e.name
    local d = math.min(distance(t, e.name:lower()), distance(t, last:lower()))
    if d <= math.max(1, #t // 3) or e.name:lower():find(t, 1, true) then
      scored[#scored + 1] = { e.name, d }
    end
  end
  local function maybe(name, word)
    local d = distance(t, word)
    if d <= math.max(1, #t // 3) then scored[#scored + 1] = { name, d } end
  end
  for _, s in ipairs(idx.sections) do
    local name = s.title:lower()
    maybe(name, name)
    for w in name:gmatch("%w+") do if #w > 3 then maybe(name, w) end end
    for _, sub in ipairs(s.subsections or {}) do
      maybe(sub.title, sub.name)
      for w in sub.name:gmatch("%w+") do if #w > 3 then maybe(sub.title, w) end end
    end
  end
  for name in pairs(idx.terms) do maybe(name, name:lower()) end
  for name in pairs(parameters()) do if #name > 1 then maybe(name, name:lower()) end end
  table.sort(scored, function(a, b) if a[2] ~= b[2] then return a[2] < b[2] end return a[1] < b[1] end)
  local out, seen = {}, {}
  for _, s in ipairs(scored) do
    if not seen[s[1]] and #out < 5 then out[#out + 1] = s[1]; seen[s[1]] = true end
  end
  return out
end

local function no_help(topic)
  local sug = suggestions(topic)
  local msg = "no help for '" .. topic .. "'"
  if #sug > 0 then msg = msg .. "; did you mean " .. table.concat(sug, ", ") .. "?" end
  return nil, msg .. "  (help() lists the topics)"
end

-- text for a topic name
local function lookup(topic)
  local idx = build()
  local e = idx.byname[topic]
  if e then return show_entry(e) end
  -- "truck.scale" for "truck:scale" and the other way round
  local alt = topic:find(":", 1, true) and topic:gsub(":", ".") or topic:gsub("%.([^.]*)$", ":%1")
  if idx.byname[alt] then return show_entry(idx.byname[alt]) end
  -- a glossary term or a vehicle parameter, with what else has the name
  local term, par, pname = idx.terms[topic], parameters()[topic], topic
  if not term and not par then                     -- the same names in any case ("DLC", "kt2")
    local lt = topic:lower()
    for name, tm in pairs(idx.terms) do if name:lower() == lt then term = tm end end
    for name, list in pairs(parameters()) do if name:lower() == lt then par, pname = list, name end end
  end
  if term or par then
    local parts, also = {}, {}
    if term then parts[#parts + 1] = show_term(term) end
    if par then parts[#parts + 1] = show_parameter(pname, par) end
    local t = topic:lower()
    for _, en in ipairs(idx.entries) do
      if (en.name:match("[^.:]+$") or ""):lower() == t then also[#also + 1] = en.name end
    end
    for _, s in ipairs(idx.sections) do
      for _, sub in ipairs(s.subsections or {}) do
        for w in sub.name:gmatch("%w+") do if w == t then also[#also + 1] = sub.title; break end end
      end
    end
    if #also > 0 then parts[#parts + 1] = "See also:\n" .. titles(also, 2) end
    return table.concat(parts, "\n\n")
  end
  -- a unique last name: "scale" for truck:scale
  local hits = {}
  for _, en in ipairs(idx.entries) do
    local last = en.name:match("[^.:]+$")
    if last == topic then hits[#hits + 1] = en end
  end
  if #hits == 1 then return show_entry(hits[1]) end
  if #hits > 1 then
    local names = {}
    for _, h in ipairs(hits) do names[#names + 1] = h.name end
    return "'" .. topic .. "' is ambiguous; one of:\n" .. columns(names, 2)
  end
  -- a section or subsection by its whole title, then a section by any word
  -- of its title ("session", "trucks", "truck")
  local t = topic:lower()
  for _, s in ipairs(idx.sections) do
    if s.title:lower() == t then return show_section(s) end
  end
  for _, s in ipairs(idx.sections) do
    for _, sub in ipairs(s.subsections or {}) do
      if sub.name == t then return show_entry(sub) end
    end
  end
  for _, s in ipairs(idx.sections) do
    for w in s.title:lower():gmatch("[%w]+") do
      if w == t or w == t .. "s" then return show_section(s) end
    end
  end
  -- a glossary term or a vehicle parameter by its name, and subsections by
  -- a prefix of the title or of any word of it ("multiplier" finds "A
  -- multiplier sweep", "safe" "A safe-speed search"): one candidate is
  -- shown, several listed
  local subs = {}
  for _, s in ipairs(idx.sections) do
    for _, sub in ipairs(s.subsections or {}) do
      -- (a prefix of one or two letters matches whole words only: "a")
      local n = #t >= 3 and #t or -1
      local hit = n > 0 and sub.name:sub(1, n) == t
      for w in sub.name:gmatch("%w+") do hit = hit or (n > 0 and w:sub(1, n) == t) or w == t end
      if hit then subs[#subs + 1] = sub end
    end
  end
  if #subs == 1 then return show_entry(subs[1]) end
  if #subs > 0 then
    local names = {}
    for _, sub in ipairs(subs) do names[#names + 1] = sub.title end
    return "'" .. topic .. "' is ambiguous; one of (help \"title\"):\n" .. titles(names, 2)
  end

  -- everything under a prefix: "truck" lists truck.* and truck:*
  local under = {}
  for _, en in ipairs(idx.entries) do
    if en.name:sub(1, #topic + 1) == topic .. "." or en.name:sub(1, #topic + 1) == topic .. ":" then
      under[#under + 1] = en.name
    end
  end
  if #under > 0 then return topic .. ":\n" .. columns(under, 2) end
  return no_help(topic)
end

-- M.names() -> every topic help knows by name, sorted: entries, section
-- and subsection titles (in lower case), glossary terms, parameter names
-- (what completes after help ")
function M.names()
  local idx, set, out = build(), {}, {}
  for name in pairs(idx.byname) do set[name] = true end
  for _, s in ipairs(idx.sections) do
    set[s.title:lower()] = true
    for _, sub in ipairs(s.subsections or {}) do set[sub.name] = true end
  end
  for name in pairs(idx.terms) do set[name] = true end
  for name in pairs(parameters()) do set[name] = true end
  for name in pairs(set) do out[#out + 1] = name end
  table.sort(out)
  return out
end

-- M.text(topic) -> text, or nil and a message; topic may be a value
function M.text(topic)
  if topic == nil then return topics() end
  local ty = type(topic)
  if ty == "string" then return lookup(topic) end
  if ty == "function" then
    local names = names_of(topic)
    for _, n in ipairs(names) do
      if build().byname[n] then return show_entry(build().byname[n]) end
    end
    if #names > 0 then return no_help(names[1]) end
    return nil, "no help for this function (it is not one of vrsh's named functions)"
  end
  if rawequal(topic, rawget(_G, "help")) then return lookup("help") end
  -- a table or object: the entries of its module or type
  local mt = debug.getmetatable(topic)
  local tname = mt and rawget(mt, "__name")
  if type(tname) == "string" and tname:match("^vrsh%.") then return lookup(tname:sub(6)) end
  if ty == "table" then
    for k, v in next, _G do
      if rawequal(v, topic) and type(k) == "string" then return lookup(k) end
    end
  end
  return nil, "no help for a " .. ty .. " value; help() lists the topics"
end

function M.help(topic, ...)
  if select("#", ...) > 0 then error("help: expects one topic (a name or a value), got " .. (select("#", ...) + 1), 2) end
  local _, cols = vrsh.terminal()
  local saved = WIDTH
  if cols and cols - 1 < WIDTH then WIDTH = math.max(40, cols - 1) end   -- narrow terminals
  local ok, text, err = pcall(M.text, topic)
  WIDTH = saved
  if not ok then error(text, 0) end
  io.stdout:flush()
  vrsh.page((text or err) .. "\n")                 -- long texts through a pager at a terminal
end

return M
