-- suggest.lua — "did you mean": the closest name to a misspelt one among the
-- candidates, by the one engine every message uses (src/names.c through
-- vrsh.closest: case-insensitive Damerau distance, ties to the longer common
-- prefix).  require "vrsh.suggest"(name, candidates) -> name or nil (the
-- nearest, however far: Lua callers always offer one), candidates being a
-- list or a set (keys); .distance(a, b) is the edit distance itself (help.lua
-- ranks its topics by it).
local V = rawget(_G, "vrsh")

local function suggest(name, candidates)
  local list = candidates
  if #candidates == 0 then
    list = {}
    for k in pairs(candidates) do if type(k) == "string" then list[#list + 1] = k end end
    table.sort(list)                               -- a set has no order: alphabetical ties
  end
  return V.closest(tostring(name), list, 1, math.huge)[1]
end

return setmetatable({ distance = V.names_distance },
  { __call = function(_, name, candidates) return suggest(name, candidates) end })
