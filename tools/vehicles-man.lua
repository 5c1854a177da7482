-- tools/vehicles-man.lua — the "Library vehicles" subsection of man/vrsh-lua.7,
-- written from the data files lua/vehicles/*.lua so the manual lists every
-- parameter with its default, unit, meaning and source.
--   vrsh tools/vehicles-man.lua          print the subsection
--   vrsh tools/vehicles-man.lua --write  replace it in man/vrsh-lua.7
-- tests/test_vehicles_lib.lua checks that the manual holds what this prints.
local V = require "vrsh.vehicles"
local BEGIN = '.\\" BEGIN LIBRARY (written by tools/vehicles-man.lua from lua/vehicles/*.lua)'
local END = '.\\" END LIBRARY'

-- roff-safe text: backslashes, leading dots and quotes, dashes
local function esc(s)
  s = tostring(s):gsub("\\", "\\e"):gsub("%-", "\\-")
  if s:match("^[.']") then s = "\\&" .. s end
  return s
end

local function num(v)
  if v == 0 then return "0" end
  local s = string.format("%.6g", v)
  return (s:gsub("e%+?(%-?)0*(%d)", "e%1%2"))
end

local function page()
  local out = { BEGIN, '.SS "Library vehicles"',
    "The vehicles of",
    ".BR truck.library() ;",
    "each is the data file",
    ".BI lua/vehicles/ name .lua",
    "(every value with its source: a publication, or \"representative\" for a",
    "typical value no publication gives).",
    "Their parameters are read with",
    ".BR t.NAME ,",
    "set with",
    ".BR \"t.NAME = v\" ,",
    "listed by",
    ".B t:params()",
    "and scaled by family with",
    ".BR t:scale ;",
    "parameters marked (>= 0) may be 0, the others must be > 0." }
  for _, name in ipairs(V.names()) do
    local s = V.spec(name)
    out[#out + 1] = ".TP 4"
    out[#out + 1] = ".B " .. name
    out[#out + 1] = esc(s.description) .. "."
    if s.builtin then
      out[#out + 1] = "The default of"
      out[#out + 1] = ".BR truck.new ;"
      out[#out + 1] = "its parameters are those of"
      out[#out + 1] = ".B truck.parameters"
      out[#out + 1] = "(vrsh\\-model(7), THE PAPER'S TRUCK)."
    else
      out[#out + 1] = string.format("%d axles; source: %s.", V.axles(s), esc(s.source))
      local fams = {}
      for f, list in pairs(s.families) do fams[#fams + 1] = f .. " (" .. table.concat(list, " ") .. ")" end
      table.sort(fams)
      if #fams > 0 then out[#out + 1] = "Families: " .. esc(table.concat(fams, ", ")) .. "." end
      out[#out + 1] = ".RS"
      for _, p in ipairs(V.params_info(s)) do
        out[#out + 1] = ".TP 8"
        out[#out + 1] = string.format(".BR %s \" %s %s\"", esc(p.name), num(p.value), p.unit == "-" and "" or esc(p.unit))
        out[#out + 1] = string.format("%s%s; %s.", esc(p.meaning), p.rule == ">=0" and " (>= 0)" or "", esc(p.source))
      end
      out[#out + 1] = ".RE"
    end
  end
  out[#out + 1] = END
  return table.concat(out, "\n") .. "\n"
end

local M = { page = page, BEGIN = BEGIN, END = END }
if arg and arg[0] and arg[0]:match("vehicles%-man%.lua$") then
  local text = page()
  if arg[1] == "--write" then
    local f = assert(io.open("man/vrsh-lua.7", "rb")); local man = f:read("a"); f:close()
    local a = man:find(BEGIN, 1, true)
    local b = man:find(END, 1, true)
    if not a then
      -- first time: replace the hand-written subsection
      a = man:find('.SS "Library vehicles"', 1, true)
      b = man:find("\n.SS ", a + 1, true)
      assert(a and b, "no Library vehicles subsection in man/vrsh-lua.7")
      man = man:sub(1, a - 1) .. text .. man:sub(b + 1)
    else
      man = man:sub(1, a - 1) .. text .. man:sub(b + #END + 1)
    end
    local tmp = "man/vrsh-lua.7.tmp"
    f = assert(io.open(tmp, "wb")); f:write(man); f:close()
    assert(os.rename(tmp, "man/vrsh-lua.7"))
  else
    io.write(text)
  end
end
return M
