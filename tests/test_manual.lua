-- test_manual.lua — every function vrsh exports to Lua has an entry in the
-- manual (man/vrsh-lua.7 or man/vrsh.1), the single source of help().
local entries = {}
for _, page in ipairs { "man/vrsh-lua.7", "man/vrsh.1" } do
  local text = assert(vrsh.embedded(page), page .. " is not embedded")
  for name in text:gmatch("\n%.SS \"?([%w_.:]+)") do entries[name] = true end
end

-- the module behind a lazy global (report, plot, sweep load on first use)
function require_lazy(name)
  local ok, m = pcall(require, "vrsh." .. name)
  return ok and m or _G[name]
end

local function missing_in(list)
  table.sort(list)
  return table.concat(list, ", ")
end

test("every global library function has a manual entry", function()
  local missing = {}
  for _, lib in ipairs { "truck", "road", "report", "plot", "sweep", "spectral", "fleet", "vrsh" } do
    local t = lib == "vrsh" and vrsh or require_lazy(lib)
    for k, v in pairs(t) do
      if type(v) == "function" and not entries[lib .. "." .. k] then missing[#missing + 1] = lib .. "." .. k end
    end
  end
  for _, g in ipairs { "simulate", "simulate_batch", "help", "pp" } do
    check(_G[g] ~= nil, "global %s missing", g)
    if not entries[g] then missing[#missing + 1] = g end
  end
  check(#missing == 0, "no manual entry for: %s", missing_in(missing))
end)

test("every method of trucks, roads and results has a manual entry", function()
  local missing = {}
  local reg = debug.getregistry()
  for mt, prefix in pairs { ["vrsh.truck"] = "truck", ["vrsh.road"] = "road", ["vrsh.result"] = "result" } do
    local m = reg[mt]
    check(type(m) == "table", "metatable %s missing", mt)
    local methods = rawget(m, "__methods")
    if type(methods) ~= "table" then methods = rawget(m, "__index") end
    check(type(methods) == "table", "%s has neither __methods nor an __index table", mt)
    local n = 0
    for k, v in pairs(methods) do
      if type(v) == "function" then
        n = n + 1
        if not entries[prefix .. ":" .. k] then missing[#missing + 1] = prefix .. ":" .. k end
      end
    end
    check(n >= 3, "%s lists only %d methods", mt, n)
  end
  check(#missing == 0, "no manual entry for: %s", missing_in(missing))
end)

test("the manual pages render without warnings", function()
  local p = io.popen("groff -man -ww -z man/vrsh-lua.7 man/vrsh.1 man/vrsh-model.7 2>&1")
  if not p then return end
  local out = p:read("a"); p:close()
  check(out == "", "groff warns: %s", out)
end)
