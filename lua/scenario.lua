-- scenario.lua — what every scenario script shares (require "vrsh.scenario"):
--   vrsh scenarios/NAME.lua [DIR] [--quick] [--KEY=N ...] [-h]
-- the command line (options, parse, cli), the output (save: a table in txt,
-- CSV and JSON; plot: PNG and SVG; curves: plot curves from rows), the wall
-- clock, and the Lua files beside the script (load).
-- scenario.options(name, argv, spec) reads the command line.  spec.full and
-- spec.quick are the two sets of defaults (tables of any fields); spec.numbers
-- names the numeric options a user may set, each {integer = bool, min =
-- number}; the result is a copy of the chosen defaults with the options given
-- laid over it, plus name, dir (spec.dir or results/NAME, created), quick
-- (boolean), workers (nil: every core) and formats (png; png and svg in the
-- full form).  A bad command line prints "vrsh: why" and the usage and exits
-- with status 2; -h prints the usage and exits 0.
local report = require "vrsh.report"
local plot = require "vrsh.plot"
local fmt = string.format

local M = {}

-- The command line -----------------------------------------------------------

local function deepcopy(t)
  if type(t) ~= "table" then return t end
  local c = {}
  for k, v in pairs(t) do c[k] = deepcopy(v) end
  return c
end

-- "--name=value": a number (an integer if asked) >= min, or a usage error
function M.number_option(name, a, integer, min)
  local key, text = a:match("^%-%-(%w+)=(.*)$")
  local v = tonumber(text)
  if v and integer then v = math.tointeger(v) end
  if not v or v ~= v or v == math.huge or v < min then
    error(fmt("%s: option --%s must be %s >= %g (got '%s')", name or "scenario", key,
      integer and "an integer" or "a number", min, text), 0)
  end
  return v
end

function M.mkdir(dir, name)
  local ok = os.execute("mkdir -p '" .. dir:gsub("'", "'\\''") .. "' 2>/dev/null")
  if not ok then error(fmt("%s: cannot create the output directory '%s'", name or "scenario", dir), 0) end
end

-- scenario.parse(name, argv, spec) -> cfg, as scenario.options, but a usage
-- error raises (the message without a position) instead of exiting
function M.parse(name, argv, spec)
  local numbers = spec.numbers or {}
  local dir, isquick, given = nil, false, {}
  for i = 1, #(argv or {}) do
    local a = argv[i]
    local key = a:match("^%-%-(%w+)=")
    if a == "--quick" then isquick = true
    elseif key and (numbers[key] or key == "workers") then
      local n = numbers[key] or { integer = true, min = 1 }
      given[key] = M.number_option(name, a, n.integer, n.min)
    elseif a == "-h" or a == "--help" then print(spec.usage); os.exit(0)
    elseif a:sub(1, 1) == "-" then error(fmt("%s: unknown option '%s'\n%s", name, a, spec.usage), 0)
    elseif dir == nil then dir = a
    else error(fmt("%s: more than one output directory ('%s', '%s')", name, dir, a), 0) end
  end
  local cfg = deepcopy(isquick and spec.quick or spec.full)
  for k, v in pairs(given) do cfg[k] = v end
  cfg.name = name
  cfg.quick = isquick
  cfg.dir = dir or spec.dir or ("results/" .. name)
  cfg.formats = isquick and { "png" } or { "png", "svg" }   -- the quick form draws PNG only (tests)
  M.mkdir(cfg.dir, name)
  return cfg
end

-- scenario.cli(argv, name, parse) -> parse(argv, name); a usage error prints
-- the message and the usage on stderr and exits with status 2
function M.cli(argv, name, parse)
  local ok, cfg = pcall(parse, argv, name)
  if not ok then
    io.stderr:write("vrsh: ", tostring(cfg), "\n")
    os.exit(2)
  end
  return cfg
end

function M.options(name, argv, spec)
  return M.cli(argv, name, function(a, n) return M.parse(n, a, spec) end)
end

-- the number of online cores (what simulate_batch uses by default)
function M.cores() return vrsh.cores() end

-- wall-clock seconds (os.clock is CPU time of all threads)
function M.now() return vrsh.clock() end

-- scenario.load(file) -> what the Lua file beside the running script returns
-- (in the directory of arg[0]; the current one for a script named without one)
function M.load(file)
  local script = rawget(_G, "arg") and arg[0]
  local dir = type(script) == "string" and script:match("^(.*)/[^/]*$") or "."
  return dofile(dir .. "/" .. file)
end

-- Output -----------------------------------------------------------------------

-- scenario.save(cfg, name, rows, columns, title [, json [, csv_columns]]):
-- print the table and write DIR/name.txt, .csv, .json (json: what to write
-- instead of rows); returns the text
function M.save(cfg, name, rows, columns, title, json, csv_columns)
  local text = report.table(rows, columns, { title = title })
  print(text); print()
  local base = cfg.dir .. "/" .. name
  report.write(base .. ".txt", text .. "\n")
  report.csv(rows, base .. ".csv", csv_columns or columns)
  report.json(json or rows, base .. ".json")
  return text
end

-- scenario.plot(cfg, name, opts): plot.curves to DIR/name.EXT for each of
-- cfg.formats (size 900x560 unless opts.size); a missing or failing gnuplot
-- is reported on stderr and the scenario goes on (false).  Every file drawn
-- is added to scenario.plotted.
M.plotted = {}
function M.plot(cfg, name, o)
  for _, ext in ipairs(cfg.formats) do
    local po = {}
    for k, v in pairs(o) do po[k] = v end
    po.file = cfg.dir .. "/" .. name .. "." .. ext
    po.size = po.size or { 900, 560 }
    local ok, err = pcall(plot.curves, po)
    if not ok then
      io.stderr:write(cfg.name or "scenario", ": no plot ", name, ".", ext, ": ", tostring(err), "\n")
      return false
    end
    M.plotted[#M.plotted + 1] = po.file
  end
  return true
end

-- scenario.curves(rows, x, y, select [, yerr]) -> curves for plot.curves, one
-- per title that select(row) gives (nil: the row is left out), sorted by
-- title; y and yerr are column names or functions of the row
function M.curves(rows, x, y, select, yerr)
  local by, order = {}, {}
  for _, r in ipairs(rows) do
    local t = select(r)
    if t then
      if not by[t] then by[t] = { x = {}, y = {}, yerr = yerr and {} or nil, title = t }; order[#order + 1] = t end
      local c = by[t]
      c.x[#c.x + 1] = r[x]
      c.y[#c.y + 1] = type(y) == "function" and y(r) or r[y]
      if yerr then c.yerr[#c.yerr + 1] = type(yerr) == "function" and yerr(r) or r[yerr] end
    end
  end
  table.sort(order)
  local out = {}
  for _, t in ipairs(order) do out[#out + 1] = by[t] end
  return out
end

return M
