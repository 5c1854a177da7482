-- vehicles.lua — the vehicle library (require "vrsh.vehicles"): the data-only
-- files lua/vehicles/NAME.lua (embedded in the binary; the source tree beside
-- this module when they are not), loaded in an empty environment, validated,
-- and turned into plain vrsh-model(7), THE DESCRIPTION descriptions for truck.build with every
-- expression evaluated over the vehicle's named parameters.  The C side
-- (truck.new(name), truck.library(), t.NAME, t:scale) is built on this.
--   V.names()                 sorted library names
--   V.spec(name)              the validated spec (cached): name, description, source,
--                             builtin (+ axles) or params (list of {name, value, unit,
--                             meaning, source, rule}), index (NAME -> position),
--                             families (FAMILY -> {NAME, ...})
--   V.load(text, name[, file]) a spec from a file's text (not cached)
--   V.describe(spec, values)  a plain description; V.defaults(spec) {NAME = default}
--   V.params_info(spec)       copies of the parameter records, in file order
--   V.check_value(spec, name, v)  nil or "must be > 0 kg (got -1)"
--   V.library(), V.axles(spec), V.tyre_axles(desc)   axle numbers as vrsh-model(7), THE DESCRIPTION
-- Errors raise, naming the file or the vehicle and the element.
local suggest = require "vrsh.suggest"

local V = {}
local fmt, concat, sort = string.format, table.concat, table.sort
local mtype = math.type

local DIR = "lua/vehicles/"          -- the embedded names: lua/vehicles/NAME.lua

-- the fields of a description that hold names, not numbers; every other string
-- in `vehicle` is an expression over the parameters
local NAME_FIELDS = { name = true, upper = true, lower = true, body = true, track = true }
local TOP = { name = 1, description = 1, source = 1, builtin = 1, axles = 1, params = 1, families = 1, vehicle = 1 }
local RULES = { [">0"] = true, [">=0"] = true }
local KEYWORDS = {}
for w in ([[and break do else elseif end false for function goto if in local nil not or repeat
  return then true until while]]):gmatch("%a+") do KEYWORDS[w] = true end

local function isfinite(v) return type(v) == "number" and v == v and v ~= math.huge and v ~= -math.huge end

-- Finding the files ------------------------------------------------------------

local host = rawget(_G, "vrsh")

-- the source tree beside this module, for a binary built before lua/vehicles/*.lua
-- was embedded (or this module run from a file): lua/vehicles.lua -> lua/vehicles/
local function tree_dir()
  local src = debug.getinfo(1, "S").source
  local base = type(src) == "string" and src:match("^@(.*)%.lua$")
  return base and (base .. "/") or DIR
end

local function readfile(path)
  local f = io.open(path, "rb")
  if not f then return nil end
  local s = f:read("a")
  f:close()
  return s
end

-- the text of lua/vehicles/NAME.lua and the name it is reported under, or nil
local function file_text(name)
  local key = DIR .. name .. ".lua"
  if host and host.embedded then
    local s = host.embedded(key)
    if s then return s, key end
  end
  local path = tree_dir() .. name .. ".lua"
  local s = readfile(path)
  if s then return s, key end
  return nil
end

local names_cache
-- V.names() -> sorted list of the library's vehicle names
function V.names()
  if names_cache then
    local c = {}
    for i, n in ipairs(names_cache) do c[i] = n end
    return c
  end
  local list, seen = {}, {}
  local function add(n)
    if n and n:match("^[%w_]+$") and not seen[n] then seen[n] = true; list[#list + 1] = n end
  end
  if host and host.embedded then
    for _, f in ipairs(host.embedded() or {}) do add(f:match("^lua/vehicles/(.+)%.lua$")) end
  end
  if #list == 0 then
    -- not embedded: list the source tree (a development build)
    local dir = tree_dir()
    local ok, p = pcall(io.popen, "ls -1 '" .. dir:gsub("'", "'\\''") .. "' 2>/dev/null")
    if ok and p then
      for line in p:lines() do add(line:match("^(.+)%.lua$")) end
      p:close()
    end
  end
  sort(list)
  names_cache = list
  return V.names()
end

-- Validation -----------------------------------------------------------------

local function fail(file, msg) error(fmt("%s: %s", file, msg), 0) end

local function got(v)
  if type(v) == "string" then return "'" .. v .. "'" end
  if type(v) == "number" then return fmt("%g", v) end
  return type(v)
end

local function check_params(file, spec)
  local params = spec.params
  if type(params) ~= "table" then fail(file, "'params' must be a list of {name, default, unit, meaning, source[, rule]}") end
  local index, list = {}, {}
  for k in pairs(params) do
    if mtype(k) ~= "integer" or k < 1 or k > #params then
      fail(file, fmt("'params' must be a list (found the key %s)", got(k)))
    end
  end
  for i, p in ipairs(params) do
    local where = fmt("params[%d]", i)
    if type(p) ~= "table" then fail(file, fmt("%s must be {name, default, unit, meaning, source[, rule]} (got %s)", where, type(p))) end
    if type(p[1]) == "string" then where = fmt("params[%d] ('%s')", i, p[1]) end
    local n = 0
    for k in pairs(p) do
      if mtype(k) ~= "integer" then fail(file, fmt("%s has a field %s: give the values in order {name, default, unit, meaning, source[, rule]}", where, got(k))) end
      n = n + 1
    end
    if n ~= #p or (#p ~= 5 and #p ~= 6) then
      fail(file, fmt("%s must have 5 or 6 fields {name, default, unit, meaning, source[, rule]} (got %d)", where, n))
    end
    local name, value, unit, meaning, source, rule = p[1], p[2], p[3], p[4], p[5], p[6] or ">0"
    if type(name) ~= "string" or not name:match("^[%a_][%w_]*$") or KEYWORDS[name] or name == "math" then
      fail(file, fmt("%s: the name must be a Lua identifier other than 'math' (got %s)", where, got(name)))
    end
    if index[name] then fail(file, fmt("%s: duplicate parameter name (also params[%d])", where, index[name])) end
    if not isfinite(value) then fail(file, fmt("%s: the default must be a finite number (got %s)", where, got(value))) end
    if type(unit) ~= "string" or unit == "" then fail(file, fmt("%s: the unit must be a string such as \"kg\" or \"-\" (got %s)", where, got(unit))) end
    if type(meaning) ~= "string" or #meaning < 3 then fail(file, fmt("%s: the meaning must be a string (got %s)", where, got(meaning))) end
    if type(source) ~= "string" or #source < 3 then fail(file, fmt("%s: the source must be a string (got %s); say 'representative' when there is none", where, got(source))) end
    if not RULES[rule] then fail(file, fmt("%s: the rule must be \">0\" or \">=0\" (got %s)", where, got(rule))) end
    if rule == ">0" and not (value > 0) or rule == ">=0" and not (value >= 0) then
      fail(file, fmt("%s: the default %s breaks its rule %s", where, got(value), rule))
    end
    index[name] = i
    list[i] = { name = name, value = value, unit = unit, meaning = meaning, source = source, rule = rule }
  end
  return list, index
end

local function check_families(file, fam, index)
  if fam == nil then return {} end
  if type(fam) ~= "table" then fail(file, "'families' must be a table {FAMILY = {param, ...}}") end
  local out = {}
  for k, list in pairs(fam) do
    if type(k) ~= "string" or not k:match("^[%a_][%w_]*$") then fail(file, fmt("families: the family name must be an identifier (got %s)", got(k))) end
    if type(list) ~= "table" or #list == 0 then fail(file, fmt("families.%s must be a non-empty list of parameter names", k)) end
    local seen, copy = {}, {}
    for i, n in ipairs(list) do
      if not index[n] then
        fail(file, fmt("families.%s[%d]: '%s' is not a parameter (did you mean '%s'?)", k, i, tostring(n),
          tostring(suggest(tostring(n), index))))
      end
      if seen[n] then fail(file, fmt("families.%s[%d]: '%s' is listed twice", k, i, n)) end
      seen[n] = true
      copy[i] = n
    end
    out[k] = copy
  end
  return out
end

-- the environment of an expression: the parameters of the current evaluation
-- and math; reading anything else is an error, and so is any assignment
local function make_env(spec)
  local env = {}
  setmetatable(env, {
    __index = function(_, k)
      local cur = spec._current
      local v = cur and cur[k]
      if v ~= nil then return v end
      if k == "math" then return math end
      error(fmt("unknown name '%s' (the parameters are %s%s)", tostring(k),
        concat(spec._names, ", ", 1, math.min(#spec._names, 8)), #spec._names > 8 and ", ..." or ""), 0)
    end,
    __newindex = function(_, k) error(fmt("an expression cannot assign '%s'", tostring(k)), 0) end,
  })
  return env
end

-- walk the description: compile every expression, keep the layout as a list of
-- {path, table, key, fn} so V.describe fills a copy without walking again
local function compile_vehicle(file, spec, veh)
  if type(veh) ~= "table" then fail(file, "'vehicle' must be a table (a vrsh-model(7), THE DESCRIPTION description)") end
  local exprs = {}
  local env = make_env(spec)
  local function walk(t, path, depth)
    if depth > 4 then fail(file, fmt("vehicle%s: nested too deeply for a description", path)) end
    for k, v in pairs(t) do
      if type(k) ~= "string" and mtype(k) ~= "integer" then fail(file, fmt("vehicle%s: keys must be names or list indices (got %s)", path, type(k))) end
      local p = mtype(k) == "integer" and fmt("%s[%d]", path, k) or (path == "" and k or path .. "." .. k)
      local ty = type(v)
      if ty == "table" then
        walk(v, p, depth + 1)
      elseif ty == "string" and not NAME_FIELDS[k] then
        local fn, err = load("return (" .. v .. ")", "=" .. p, "t", env)
        if not fn then
          fail(file, fmt("vehicle.%s: '%s' is not an expression: %s", p, v, (tostring(err):gsub("^[^:]*:%d+: ", ""))))
        end
        exprs[#exprs + 1] = { path = p, text = v, fn = fn }
      elseif ty ~= "number" and ty ~= "string" and ty ~= "boolean" then
        fail(file, fmt("vehicle.%s must be a number, a string or a table (got %s)", p, ty))
      end
    end
  end
  if veh.name ~= nil and veh.name ~= spec.name then
    fail(file, fmt("vehicle.name must be absent or '%s' (got %s)", spec.name, got(veh.name)))
  end
  walk(veh, "", 1)
  sort(exprs, function(a, b) return a.path < b.path end)
  return exprs
end

-- evaluate one expression with the parameters `values`
local function evaluate(spec, e, values)
  spec._current = values
  local ok, v = pcall(e.fn)
  spec._current = nil
  if not ok then return nil, fmt("'%s': %s", e.text, tostring(v)) end
  if type(v) ~= "number" then return nil, fmt("'%s' gave a %s, not a number", e.text, type(v)) end
  if not isfinite(v) then return nil, fmt("'%s' gave %s", e.text, fmt("%g", v)) end
  return v
end

local cache = {}

-- V.load(text, name [, file]) -> a validated spec from the text of a vehicle
-- file (not cached; V.spec loads the library's files through it); errors name
-- `file` (default "lua/vehicles/NAME.lua")
function V.load(text, name, file)
  if type(text) ~= "string" then error(fmt("vehicles.load: text must be a string (got %s)", type(text)), 2) end
  if type(name) ~= "string" or not name:match("^[%w_]+$") then
    error(fmt("vehicles.load: name must be a word of letters, digits and _ (got %s)", got(name)), 2)
  end
  file = file or (DIR .. name .. ".lua")
  local chunk, err = load(text, "=" .. file, "t", {})
  if not chunk then error(tostring(err), 0) end
  local ok, spec = pcall(chunk)
  if not ok then
    local msg = tostring(spec)
    error(msg:sub(1, #file + 1) == file .. ":" and msg or fmt("%s: %s", file, msg), 0)
  end
  if type(spec) ~= "table" then fail(file, fmt("the file must return a table (got %s)", type(spec))) end
  for k in pairs(spec) do
    if not TOP[k] then
      fail(file, fmt("unknown field %s (did you mean '%s'?)", got(k), tostring(suggest(tostring(k), TOP))))
    end
  end
  if spec.name ~= name then fail(file, fmt("name must be '%s', the file's name (got %s)", name, got(spec.name))) end
  for _, k in ipairs { "description", "source" } do
    if type(spec[k]) ~= "string" or #spec[k] < 3 then fail(file, fmt("'%s' must be a string (got %s)", k, got(spec[k]))) end
  end
  local out = { name = name, description = spec.description, source = spec.source, file = file }
  if spec.builtin ~= nil then
    if spec.builtin ~= true then fail(file, fmt("'builtin' must be true or absent (got %s)", got(spec.builtin))) end
    for _, k in ipairs { "params", "families", "vehicle" } do
      if spec[k] ~= nil then fail(file, fmt("a builtin vehicle has no '%s' (its parameters are the C table)", k)) end
    end
    if mtype(spec.axles) ~= "integer" or spec.axles < 1 then
      fail(file, fmt("a builtin vehicle must give 'axles', an integer >= 1 (got %s)", got(spec.axles)))
    end
    out.builtin, out.axles = true, spec.axles
    out.params, out.index, out.families, out._names = {}, {}, {}, {}
    return out
  end
  if spec.vehicle == nil then fail(file, "'vehicle' (the description) is required unless builtin = true") end
  if spec.params == nil then fail(file, "'params' is required unless builtin = true ({} for none)") end
  out.params, out.index = check_params(file, spec)
  out.families = check_families(file, spec.families, out.index)
  out._names = {}
  for i, p in ipairs(out.params) do out._names[i] = p.name end
  out.vehicle = spec.vehicle
  out.exprs = compile_vehicle(file, out, spec.vehicle)
  -- every expression must evaluate with the defaults, and every parameter be used
  local used, defaults = {}, V.defaults(out)
  local probe = setmetatable({}, { __index = function(_, k) used[k] = true; return defaults[k] end })
  for _, e in ipairs(out.exprs) do
    local _, eerr = evaluate(out, e, probe)
    if eerr then fail(file, fmt("vehicle.%s: %s", e.path, eerr)) end
  end
  for _, p in ipairs(out.params) do
    if not used[p.name] then fail(file, fmt("parameter '%s' is not used by the vehicle", p.name)) end
  end
  if spec.axles ~= nil then
    local n = V.axles(out)
    if spec.axles ~= n then fail(file, fmt("'axles' is %s but the tyres make %d axles", got(spec.axles), n)) end
  end
  return out
end

local function load_spec(name)
  local text, file = file_text(name)
  if not text then return nil end
  return V.load(text, name, file)
end

-- V.spec(name) -> the loaded, validated spec (cached)
function V.spec(name)
  if type(name) ~= "string" then error(fmt("vehicle name must be a string (got %s)", type(name)), 2) end
  local s = cache[name]
  if s then return s end
  s = name:match("^[%w_]+$") and load_spec(name)
  if not s then
    local list = V.names()
    local near = suggest(name, list)
    error(fmt("unknown vehicle '%s' (%struck.library() lists them)", name,
      near and fmt("did you mean '%s'?; ", near) or ""), 2)
  end
  cache[name] = s
  return s
end

-- Values ---------------------------------------------------------------------

-- V.defaults(spec) -> {NAME = default}
function V.defaults(spec)
  local d = {}
  for _, p in ipairs(spec.params) do d[p.name] = p.value end
  return d
end

-- V.params_info(spec) -> {{name=, value=, unit=, meaning=, source=, rule=}, ...} in file order
function V.params_info(spec)
  local out = {}
  for i, p in ipairs(spec.params) do
    out[i] = { name = p.name, value = p.value, unit = p.unit, meaning = p.meaning, source = p.source, rule = p.rule }
  end
  return out
end

-- V.check_value(spec, name, v) -> nil, or what is wrong ("must be > 0 kg (got -1)")
function V.check_value(spec, name, v)
  local i = spec.index[name]
  if not i then
    local near = suggest(tostring(name), spec._names)
    return fmt("is not a parameter of vehicle '%s'%s", spec.name, near and fmt(" (did you mean '%s'?)", near) or "")
  end
  local p = spec.params[i]
  if type(v) ~= "number" then return fmt("must be a number (got %s)", type(v)) end
  if not isfinite(v) then return fmt("must be a finite number (got %g)", v) end
  local pos = p.rule == ">0"
  if pos and not (v > 0) or not pos and not (v >= 0) then
    local unit = (p.unit == "-" or p.unit == "") and "" or (" " .. p.unit)
    return fmt("must be %s 0%s (got %g)", pos and ">" or ">=", unit, v)
  end
  return nil
end

local function deepcopy(t)
  local c = {}
  for k, v in pairs(t) do c[k] = type(v) == "table" and deepcopy(v) or v end
  return c
end

-- set the value at a path "tyres[3].k" / "g" in a description
local function set_path(t, path, v)
  local keys = {}
  for part in path:gmatch("[^%.]+") do
    local key, rest = part:match("^([^%[]*)(.*)$")
    if key ~= "" then keys[#keys + 1] = key end
    for idx in rest:gmatch("%[(%d+)%]") do keys[#keys + 1] = tonumber(idx) end
  end
  for i = 1, #keys - 1 do t = t[keys[i]] end
  t[keys[#keys]] = v
end

-- V.describe(spec, values) -> a plain description (numbers only) for truck.build;
-- values = {NAME = number}, missing names take their defaults
function V.describe(spec, values)
  if spec.builtin then
    error(fmt("vehicle '%s' is built in: its parameters are the C table (truck.new() or truck.new('%s'))",
      spec.name, spec.name), 2)
  end
  local cur = V.defaults(spec)
  if values ~= nil then
    if type(values) ~= "table" then error(fmt("vehicle '%s': values must be a table {NAME = number} (got %s)", spec.name, type(values)), 2) end
    for k, v in pairs(values) do
      if not spec.index[k] then
        local near = suggest(tostring(k), spec._names)
        error(fmt("vehicle '%s': unknown parameter '%s'%s", spec.name, tostring(k),
          near and fmt(" (did you mean '%s'?)", near) or ""), 2)
      end
      local why = V.check_value(spec, k, v)
      if why then error(fmt("vehicle '%s': parameter '%s' %s", spec.name, tostring(k), why), 2) end
      cur[k] = v
    end
  end
  local desc = deepcopy(spec.vehicle)
  for _, e in ipairs(spec.exprs) do
    local v, err = evaluate(spec, e, cur)
    if err then error(fmt("vehicle '%s': %s: %s", spec.name, e.path, err), 2) end
    set_path(desc, e.path, v)
  end
  desc.name = spec.name
  return desc
end

-- V.unknown(spec, name) -> the message for a name that is not a parameter
function V.unknown(spec, name)
  local near = suggest(tostring(name), spec._names)
  return fmt("unknown parameter or method '%s' of vehicle '%s' (%st:params() lists the parameters)", tostring(name),
    spec.name, near and fmt("did you mean '%s'?; ", near) or "")
end

-- V.scale(spec, values, family, f): multiply in place every parameter of the
-- family (or the one parameter of that name) by f; nil, or what is wrong
function V.scale(spec, values, family, f)
  local list = spec.families[family] or (spec.index[family] and { family })
  if not list then
    local fams = {}
    for k in pairs(spec.families) do fams[#fams + 1] = k end
    sort(fams)
    local near = suggest(tostring(family), fams) or suggest(tostring(family), spec._names)
    return fmt("unknown family '%s' of vehicle '%s' (%sfamilies: %s; or a parameter name)", tostring(family), spec.name,
      near and fmt("did you mean '%s'?; ", near) or "", concat(fams, " "))
  end
  for _, n in ipairs(list) do
    values[n] = values[n] * f
    local why = V.check_value(spec, n, values[n])
    if why then return fmt("parameter '%s' %s (after x%g)", n, why, f) end
  end
  return nil
end

-- Axles ----------------------------------------------------------------------

-- the axle numbers of the tyres of a plain description (vrsh-model(7), THE DESCRIPTION `axle`):
-- walking front to back, a tyre within 1 mm of the front-most tyre of the
-- current axle joins it, else starts the next; an explicit `axle` is kept
function V.tyre_axles(desc)
  local tyres = desc.tyres or {}
  local order = {}
  for i = 1, #tyres do order[i] = i end
  sort(order, function(a, b)
    if tyres[a].x ~= tyres[b].x then return tyres[a].x < tyres[b].x end
    return a < b
  end)
  local out, n, front = {}, 0, nil
  for _, i in ipairs(order) do
    if front == nil or tyres[i].x - front > 1e-3 then n = n + 1; front = tyres[i].x end
    out[i] = tyres[i].axle or n
  end
  return out
end

-- V.axles(spec) -> the number of axles of a library vehicle (with its defaults)
function V.axles(spec)
  if spec.builtin then return spec.axles end
  local seen, n = {}, 0
  for _, a in pairs(V.tyre_axles(V.describe(spec))) do
    if not seen[a] then seen[a] = true; n = n + 1 end
  end
  return n
end

-- V.library() -> {{name=, axles=, description=}, ...} sorted by name (what
-- truck.library() returns)
function V.library()
  local out = {}
  for i, n in ipairs(V.names()) do
    local s = V.spec(n)
    out[i] = { name = n, axles = V.axles(s), description = s.description }
  end
  return out
end

return V
