-- scenario.lua — what every scenario script shares (require "vrsh.scenario"):
--   vrsh scenarios/NAME.lua [DIR] [--quick] [--KEY=N ...] [-h]
-- the command line (options, parse, cli), the output (save: a table in txt,
-- CSV and JSON; plot: PNG and SVG; curves: plot curves from rows), the wall
-- clock, and the Lua files beside the script (load).
-- scenario.options(name, argv, spec) reads the command line.  spec.full and
-- spec.quick are the two sets of defaults (tables of any fields); spec.numbers
-- lists the numeric options a user may set, each {KEY, integer = bool, min =
-- number, help = text [, arg = metavariable]} (scenario.seeds() and
-- scenario.length() are the common two; the older form {KEY = {integer =,
-- min =}} with a spec.usage text works too); the usage is made from them and
-- spec.quick_help.  The result is a copy of the chosen defaults with the
-- options given laid over it, plus name, dir (spec.dir or results/NAME,
-- created), quick (boolean), workers (nil: every core) and formats (png; png
-- and svg in the full form).  A bad command line prints "vrsh: why" and the
-- usage and exits with status 2; -h prints the usage and exits 0.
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

-- the numeric options most scenarios take
function M.seeds(help)
  return { "seeds", integer = true, min = 1, help = help or "roads (seeds) averaged per point" }
end
function M.length(help)
  return { "length", integer = false, min = 100, arg = "M", help = help or "road length of each run in m" }
end

-- the numeric options of spec by name ({integer =, min =}), in order
local function numeric(spec)
  local byname, order = {}, {}
  for k, v in pairs(spec.numbers or {}) do
    if type(k) == "string" then byname[k] = v; order[#order + 1] = k end
  end
  table.sort(order)
  for _, v in ipairs(spec.numbers or {}) do byname[v[1]] = v; order[#order + 1] = v[1] end
  return byname, order
end

-- scenario.usage(name, spec) -> the text of -h: spec.usage, or made from the
-- options (each with its default from spec.full)
function M.usage(name, spec)
  if spec.usage then return spec.usage end
  local byname, order = numeric(spec)
  local head, lines = { fmt("usage: vrsh scenarios/%s.lua [DIR] [--quick]", name) }, {}
  local function line(opt, text) lines[#lines + 1] = fmt("  %-11s %s", opt, text) end
  line("DIR", fmt("output directory (default %s)", spec.dir or ("results/" .. name)))
  line("--quick", spec.quick_help or "a short form for tests")
  for _, k in ipairs(order) do
    local o = byname[k]
    local opt = fmt("--%s=%s", k, o.arg or "N")
    head[#head + 1] = "[" .. opt .. "]"
    local default = spec.full and spec.full[k]
    line(opt, (o.help or k) .. (default ~= nil and fmt(" (default %s)", tostring(default)) or ""))
  end
  head[#head + 1] = "[--workers=N]"
  line("--workers=N", "worker threads (default: every core)")
  return table.concat(head, " ") .. "\n" .. table.concat(lines, "\n")
end

-- scenario.parse(name, argv, spec) -> cfg, as scenario.options, but a usage
-- error raises (the message without a position) instead of exiting
function M.parse(name, argv, spec)
  local numbers = numeric(spec)
  local dir, isquick, given = nil, false, {}
  for i = 1, #(argv or {}) do
    local a = argv[i]
    local key = a:match("^%-%-(%w+)=")
    if a == "--quick" then isquick = true
    elseif key and (numbers[key] or key == "workers") then
      local n = numbers[key] or { integer = true, min = 1 }
      given[key] = M.number_option(name, a, n.integer, n.min)
    elseif a == "-h" or a == "--help" then print(M.usage(name, spec)); os.exit(0)
    elseif a:sub(1, 1) == "-" then error(fmt("%s: unknown option '%s'\n%s", name, a, M.usage(name, spec)), 0)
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

-- scenario.roads(cfg) -> roads[class][k]: the ISO 8608 road of each class
-- of cfg.classes for the seeds k = 1 .. cfg.seeds, cfg.length m long (the
-- same roads for every vehicle and speed of a scenario)
function M.roads(cfg)
  local roads = {}
  for _, c in ipairs(cfg.classes) do
    roads[c] = {}
    for k = 1, cfg.seeds do roads[c][k] = road.iso8608 { class = c, length = cfg.length, seed = k } end
  end
  return roads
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
-- cfg.formats, in one call (the formats are drawn side by side; size 900x560
-- unless opts.size), started in the background (wait = false): gnuplot draws
-- while the scenario goes on to its next runs, which on 2 cores saved the
-- serial seconds the plots of paper.lua took.  scenario.wait() waits for every
-- plot started; a scenario that plots calls it before it ends.  A missing or
-- failing gnuplot is reported on stderr (by scenario.wait) and the scenario
-- goes on.  Every file drawn is added to scenario.plotted (by scenario.wait).
M.plotted = {}
local drawing = {}   -- {job =, err =, cfg =, name =, files =} of the plots started, in order

-- one plot's end: wait for gnuplot, put the files in place (scenario.plotted)
-- or report the failure; false when it failed
local function finish(d)
  if d.done ~= nil then return d.done end
  local ok, err = d.err == nil, d.err
  if ok then ok, err = pcall(d.job.wait, d.job) end
  d.done = ok
  if ok then
    for _, f in ipairs(d.files) do M.plotted[#M.plotted + 1] = f end
  else
    local names = {}
    for k, ext in ipairs(d.cfg.formats) do names[k] = d.name .. "." .. ext end
    io.stderr:write(d.cfg.name or "scenario", ": no plot ", table.concat(names, ", "), ": ", tostring(err), "\n")
  end
  return ok
end

function M.plot(cfg, name, o)
  local po, files = {}, {}
  for k, v in pairs(o) do po[k] = v end
  for i, ext in ipairs(cfg.formats) do files[i] = cfg.dir .. "/" .. name .. "." .. ext end
  po.file = #files == 1 and files[1] or files      -- every format in one call: drawn side by side
  po.size = po.size or { 900, 560 }
  po.wait = false
  local ok, job = pcall(plot.curves, po)
  local d = { job = ok and job or nil, err = not ok and job or nil, cfg = cfg, name = name, files = files }
  -- a scenario that fails before scenario.wait still gets its plots, no
  -- temporaries, and its failures said: when the state closes this guard
  -- (made after the pending plot, so finalized before it) finishes the plot
  d.guard = setmetatable({}, { __gc = function() finish(d) end })
  drawing[#drawing + 1] = d
  return ok
end

-- scenario.wait() -> the number of plots that failed: waits for the plots
-- scenario.plot started, in order; each failure is reported on stderr
function M.wait()
  local failed, list = 0, drawing
  drawing = {}
  for _, d in ipairs(list) do
    if not finish(d) then failed = failed + 1 end
  end
  return failed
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
