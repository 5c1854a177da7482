-- plot.lua — plots through gnuplot (require "vrsh.plot", global `plot`).
-- A plot is a gnuplot script with the data inline (datablocks), run as
-- `gnuplot SCRIPT`; PNG (pngcairo) and SVG files are written beside their
-- final name and renamed into place; with no file the `dumb` terminal draws
-- the plot as text.  A missing gnuplot is a Lua error, never a crash.
local report = require "vrsh.report"

local M = { gnuplot = "gnuplot" }   -- the program run (a name on PATH or a path)

local fmt, concat = string.format, table.concat

local function shq(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end   -- sh quoting
-- gnuplot '...': '' for a quote; a line break would end the command inside the
-- string (and run what follows as gnuplot commands), so control characters
-- become spaces
local function gpq(s) return "'" .. tostring(s):gsub("'", "''"):gsub("%c", " ") .. "'" end

-- a value in a one-line error message: scalars as themselves, others by type
local function got(v)
  local t = type(v)
  if t == "string" then return (v:gsub("%c", " ")) end
  if t == "number" or t == "boolean" or t == "nil" then return tostring(v) end
  return t
end

local function num(v)
  if type(v) ~= "number" or v ~= v or v == math.huge or v == -math.huge then return "NaN" end
  return report.number(v)
end

local function readall(p)
  local f = io.open(p, "rb"); if not f then return nil end
  local s = f:read("a"); f:close(); return s
end

-- where the picture goes: "png", "svg" or "dumb" (no file)
local function output_kind(fname, file)
  if file == nil then return "dumb" end
  if type(file) ~= "string" or file == "" then
    error(fmt("%s: option 'file' must be a file name ending in .png or .svg (got %s)", fname, got(file)), 3)
  end
  local ext = file:match("%.(%w+)$")
  ext = ext and ext:lower()
  if ext == "png" or ext == "svg" then return ext end
  error(fmt("%s: option 'file' must end in .png or .svg (got '%s')", fname, file), 3)
end

local function check_size(fname, opt, kind)
  local v = opt
  if v == nil then
    if kind == "dumb" then
      local cols = tonumber(os.getenv("COLUMNS") or "")
      return { cols and math.max(40, math.min(cols, 200)) or 79, 24 }
    end
    return { 800, 500 }
  end
  if type(v) ~= "table" or math.type(v[1]) ~= "integer" or math.type(v[2]) ~= "integer"
     or v[1] < 10 or v[2] < 5 or v[1] > 10000 or v[2] > 10000 then
    error(fmt("%s: option 'size' must be {width, height}, integers in 10..10000 (%s) (got %s)", fname,
      kind == "dumb" and "characters" or "pixels", type(v) == "table" and ("{" .. tostring(v[1]) .. ", " .. tostring(v[2]) .. "}") or type(v)), 3)
  end
  return v
end

-- whether M.gnuplot can be run: a path is looked at each time; a name on
-- PATH is looked up once (a shell each time cost about 5 ms a plot)
local found = {}
local function gnuplot_available()
  local prog = M.gnuplot
  if prog:find("/") then
    local f = io.open(prog, "rb"); if f then f:close(); return true end
    return false
  end
  if found[prog] == nil then found[prog] = os.execute("command -v " .. shq(prog) .. " >/dev/null 2>&1") == true end
  return found[prog]
end

-- start(fname, body, kind, file, size) — body: the gnuplot lines after set
-- terminal/output.  Writes the script and starts gnuplot on it without
-- waiting (io.popen), so that several outputs can be drawn side by side;
-- finish(job) waits for it and returns the file name, or the dumb text.
-- Errors are raised at level lvl (default 3: the caller of the plot function).
local function start(fname, body, kind, file, size, lvl)
  lvl = lvl or 3
  -- on a cluster only rank 0 plots (vrsh-lua(7), RUNNING ON A CLUSTER)
  local v = rawget(_G, "vrsh")
  if v and v.rank and v.rank() ~= 0 then return { done = kind == "dumb" and "" or file } end
  if not gnuplot_available() then
    error(fmt("%s: gnuplot not found (looked for '%s' on PATH); install gnuplot (Debian: gnuplot-nox) to plot", fname, M.gnuplot), lvl)
  end
  local script = os.tmpname()
  local target, out
  if kind == "dumb" then
    out = os.tmpname()
    target = out
  else
    target = fmt("%s.tmp%06d.%s", file, math.random(0, 999999), kind)
    -- create the temporary ourselves: gnuplot's "cannot open file" names
    -- the temporary, not the file the user asked for
    local tf, terr = io.open(target, "wb")
    if not tf then
      if terr:sub(1, #target + 2) == target .. ": " then terr = terr:sub(#target + 3) end
      error(fmt("%s: cannot write '%s': %s", fname, file, terr), lvl)
    end
    tf:close()
  end
  local term
  if kind == "png" then term = fmt("pngcairo size %d,%d noenhanced font 'sans,10'", size[1], size[2])
  elseif kind == "svg" then term = fmt("svg size %d,%d dynamic noenhanced font 'sans,10'", size[1], size[2])
  else term = fmt("dumb size %d,%d noenhanced", size[1], size[2]) end
  local text = concat { "set terminal ", term, "\nset output ", gpq(target), "\n", body, "\nset output\n" }
  local f = assert(io.open(script, "wb"))
  local wok, werr = f:write(text)
  local cok, cerr = f:close()
  if not wok or not cok then            -- a full disk: gnuplot would draw half the data
    os.remove(script)
    if kind ~= "dumb" then os.remove(target) end
    error(fmt("%s: cannot write the gnuplot script %s: %s", fname, script, tostring(werr or cerr)), lvl)
  end
  local errf = os.tmpname()
  local pipe, perr = io.popen(shq(M.gnuplot) .. " " .. shq(script) .. " </dev/null >/dev/null 2>" .. shq(errf), "r")
  if not pipe then
    os.remove(script); os.remove(errf)
    if kind ~= "dumb" then os.remove(target) end
    error(fmt("%s: cannot run gnuplot: %s", fname, tostring(perr)), lvl)
  end
  return { fname = fname, kind = kind, file = file, target = target, out = out, script = script, errf = errf,
           pipe = pipe, lvl = lvl }
end

local function wait(job)
  if job.done then return job.done end
  local fname, kind, file, target, out = job.fname, job.kind, job.file, job.target, job.out
  local ok, how, code = job.pipe:close()
  local err = readall(job.errf) or ""
  os.remove(job.script); os.remove(job.errf)
  if not ok then
    os.remove(target)
    if how == "exit" and code == 127 then
      error(fmt("%s: gnuplot not found (cannot run '%s'); install gnuplot (Debian: gnuplot-nox) to plot", fname, M.gnuplot), job.lvl)
    end
    err = err:gsub("%s+$", ""):gsub("^%s+", "")
    error(fmt("%s: gnuplot failed (%s %s)%s", fname, tostring(how), tostring(code), err ~= "" and (": " .. err) or ""), job.lvl)
  end
  if kind == "dumb" then
    local s = readall(out) or ""
    os.remove(out)
    return (s:gsub("^\f", ""))
  end
  -- gnuplot exits 0 even when it could not write all its output (disk
  -- full): a complete PNG ends with its IEND chunk, an SVG with </svg>
  local tf = io.open(target, "rb")
  local size = tf and tf:seek("end")
  local tail = ""
  if size and size > 0 then tf:seek("set", math.max(0, size - 16)); tail = tf:read("a") or "" end
  if tf then tf:close() end
  local whole = kind == "png" and tail:sub(-8) == "IEND\174\066\096\130"
             or kind == "svg" and tail:find("</svg>%s*$") ~= nil
  if not whole then
    os.remove(target)
    err = err:gsub("%s+$", ""):gsub("^%s+", "")
    error(fmt("%s: cannot write '%s': gnuplot's output is missing or incomplete (disk full?)%s", fname, file, err ~= "" and (" (" .. err .. ")") or ""), job.lvl)
  end
  return job
end

-- the checked output into place (a file kind's job from wait)
local function commit(job)
  local target, file = job.target, job.file
  local rok, rerr = os.rename(target, file)
  if not rok then
    os.remove(target)
    error(fmt("%s: cannot write '%s': %s", job.fname, file, tostring(rerr)), job.lvl)
  end
  return file
end

local function finish(job)
  local r = wait(job)
  if type(r) == "table" then return commit(r) end
  return r
end

-- the same plot into several files: every gnuplot started (start_all), then
-- each waited for and checked (finish_all: all of them, and cleaned up, even
-- when one fails); the files are put in place only when every one was drawn
-- whole, else the first error is raised and none is replaced.  finish_all
-- returns the list of names.  Between the two the caller may go on (plot.curves
-- with wait = false): gnuplot draws while the simulations run.
local function start_all(fname, body, kinds, files, size)
  local jobs = {}
  for i = 1, #files do
    -- level 5: past pcall, start_all and plot.curves, the caller's line
    local ok, j = pcall(start, fname, body, kinds[i], files[i], size, 5)
    if not ok then return jobs, j end
    jobs[#jobs + 1] = j
  end
  return jobs
end

local function finish_all(jobs, first)
  local checked = {}
  for i, j in ipairs(jobs) do
    local ok, r = pcall(wait, j)
    if ok then checked[i] = r elseif not first then first = r end
  end
  -- all or none: no file is replaced unless every one was drawn whole
  if first then
    for _, j in pairs(checked) do if type(j) == "table" then os.remove(j.target) end end
    error(first, 0)
  end
  local out = {}
  for i, j in ipairs(checked) do
    if type(j) ~= "table" then out[i] = j
    else
      local ok, r = pcall(commit, j)
      if ok then out[i] = r else first = first or r end
    end
  end
  if first then error(first, 0) end
  return out
end

-- a plot being drawn (plot.curves with wait = false): p:wait() -> what
-- plot.curves returns, or the error it raises; waiting again returns the same
local pending = {}
pending.__index = pending
pending.__name = "vrsh.plotjob"
function pending.wait(p)
  if getmetatable(p) ~= pending then error("plotjob:wait: a pending plot expected (call it as p:wait())", 2) end
  if not p.result then
    local ok, r = pcall(finish_all, p.jobs, p.first)
    p.jobs, p.result = nil, { ok, r }
  end
  if not p.result[1] then error(p.result[2], 0) end
  if p.list then return p.result[2] end
  return p.result[2][1]
end
-- a pending plot dropped unwaited (or left when the state closes) is still
-- drawn and leaves no temporary behind; made after gnuplot's pipes, it is
-- finalized before them
pending.__gc = function(p)
  if not p.result then pcall(pending.wait, p) end
end

-- common decorations: title, labels, ranges, log axes, key, grid
local function decorations(fname, o)
  local l = {}
  local function str(k)
    local v = o[k]
    if v ~= nil and type(v) ~= "string" and type(v) ~= "number" then
      error(fmt("%s: option '%s' must be a string (got %s)", fname, k, type(v)), 3)
    end
    return v
  end
  local function range(k)
    local r = o[k]
    if r == nil then return nil end
    if type(r) ~= "table" or (r[1] ~= nil and type(r[1]) ~= "number") or (r[2] ~= nil and type(r[2]) ~= "number") then
      error(fmt("%s: option '%s' must be {min, max} in data units (got %s)", fname, k, got(r)), 3)
    end
    return fmt("[%s:%s]", r[1] and num(r[1]) or "*", r[2] and num(r[2]) or "*")
  end
  if str("title") then l[#l + 1] = "set title " .. gpq(o.title) end
  if str("xlabel") then l[#l + 1] = "set xlabel " .. gpq(o.xlabel) end
  if str("ylabel") then l[#l + 1] = "set ylabel " .. gpq(o.ylabel) end
  if range("xrange") then l[#l + 1] = "set xrange " .. range("xrange") end
  if range("yrange") then l[#l + 1] = "set yrange " .. range("yrange") end
  if o.logx then l[#l + 1] = "set logscale x" end
  if o.logy then l[#l + 1] = "set logscale y" end
  if o.grid ~= false then l[#l + 1] = "set grid" end
  l[#l + 1] = "set key " .. (o.key and tostring(o.key) or "outside right top")
  return l
end

local known_curves = { curves = 1, rows = 1, x = 1, y = 1, by = 1, yerr = 1, file = 1, size = 1, title = 1,
  xlabel = 1, ylabel = 1, xrange = 1, yrange = 1, logx = 1, logy = 1, grid = 1, key = 1, style = 1,
  hlines = 1, print = 1, wait = 1 }

local suggest = require "vrsh.suggest"

local function check_options(fname, o, known)
  for k in pairs(o) do
    if type(k) ~= "string" or not known[k] then
      error(fmt("%s: unknown option '%s' (did you mean '%s'?)", fname, tostring(k), suggest(tostring(k), known)), 3)
    end
  end
end

-- curves from a row table: rows grouped by o.by, one curve per (y key, group)
local function curves_from_rows(fname, o)
  local rows, x = o.rows, o.x
  if type(rows) ~= "table" then error(fmt("%s: option 'rows' must be a list of rows (got %s)", fname, type(rows)), 3) end
  if type(x) ~= "string" then error(fmt("%s: option 'x' must be a column name (got %s)", fname, got(x)), 3) end
  local ys = type(o.y) == "table" and o.y or { o.y }
  if #ys == 0 or type(ys[1]) ~= "string" then
    error(fmt("%s: option 'y' must be a column name or a list of them (got %s)", fname, got(o.y)), 3)
  end
  local yerrs = o.yerr and (type(o.yerr) == "table" and o.yerr or { o.yerr }) or {}
  local groups, order = {}, {}
  for _, r in ipairs(rows) do
    local g = o.by and r[o.by]
    if o.by and g == nil then error(fmt("%s: a row has no '%s' (option 'by')", fname, o.by), 3) end
    g = g == nil and "" or g
    if not groups[g] then groups[g] = {}; order[#order + 1] = g end
    local list = groups[g]; list[#list + 1] = r
  end
  local out = {}
  for iy, yk in ipairs(ys) do
    for _, g in ipairs(order) do
      local c = { x = {}, y = {}, yerr = yerrs[iy] and {} or nil }
      local list = groups[g]
      table.sort(list, function(a, b) return (tonumber(a[x]) or 0) < (tonumber(b[x]) or 0) end)
      for i, r in ipairs(list) do
        if type(r[x]) ~= "number" then error(fmt("%s: row has non-numeric '%s' = %s", fname, x, got(r[x])), 3) end
        c.x[i] = r[x]; c.y[i] = r[yk]
        if c.yerr then c.yerr[i] = r[yerrs[iy]] end
      end
      local label = o.by and ((#ys > 1 and (yk .. " ") or "") .. tostring(o.by) .. " " .. tostring(g)) or yk
      c.title = label
      c.group = o.by and tostring(g) or nil
      out[#out + 1] = c
    end
  end
  return out
end

local styles = { lines = "lines", linespoints = "linespoints", points = "points" }

-- the text plot's point markers: gnuplot's dumb terminal marks curve k with
-- the letter A, B, C ... -- which reads as class A, B, C on a plot of
-- classes B, C, D.  A curve is marked with the first character of its group
-- (or title) when those differ from curve to curve, else with 1, 2, 3 ...
local function markers(curves)
  local out, seen, ok = {}, {}, true
  for i, c in ipairs(curves) do
    local ch = tostring(c.group or c.title or ""):match("^%w")
    if not ch or seen[ch] then ok = false; break end
    seen[ch] = true
    out[i] = ch
  end
  if ok then return out end
  local digits = "123456789abcdefghijklmnopqrstuvwxyz"
  for i = 1, #curves do out[i] = digits:sub((i - 1) % #digits + 1, (i - 1) % #digits + 1) end
  return out
end

-- plot.curves{curves = {{x=, y=, title=, yerr=}, ...} | rows=, x=, y=, by=, yerr=,
--             file=, size=, title=, xlabel=, ylabel=, xrange=, yrange=, logx=,
--             logy=, hlines = {{y=, title=}...}, style=, print=, wait=}
function M.curves(o)
  local fname = "plot.curves"
  if type(o) ~= "table" then error(fmt("%s: argument must be a table of options (got %s)", fname, type(o)), 2) end
  check_options(fname, o, known_curves)
  -- file: one name, or a list of names (the same plot in each, drawn side by side)
  local files, kinds = {}, {}
  if type(o.file) == "table" then
    if #o.file == 0 then error(fmt("%s: option 'file' is an empty list (give names ending in .png or .svg)", fname), 2) end
    for i, f in ipairs(o.file) do
      local k = output_kind(fname, f)
      for j = 1, i - 1 do
        if files[j] == f then error(fmt("%s: option 'file' names '%s' twice", fname, f), 2) end
      end
      files[i], kinds[i] = f, k
    end
  else
    files[1], kinds[1] = o.file, output_kind(fname, o.file)
  end
  local kind = kinds[1]
  if o.wait ~= nil and type(o.wait) ~= "boolean" then
    error(fmt("%s: option 'wait' must be a boolean (got %s)", fname, type(o.wait)), 2)
  end
  if o.wait == false and kind == "dumb" then
    error(fmt("%s: option 'wait = false' needs 'file' (a text plot is printed at once)", fname), 2)
  end
  local size = check_size(fname, o.size, kind)
  local style = o.style or "linespoints"
  if not styles[style] then
    error(fmt("%s: option 'style' must be 'lines', 'linespoints' or 'points' (got '%s')", fname, got(style)), 2)
  end
  local curves
  if o.rows ~= nil then
    curves = curves_from_rows(fname, o)
    o.xlabel = o.xlabel or o.x
    if o.ylabel == nil and type(o.y) == "string" then o.ylabel = o.y end
  else
    curves = o.curves
    if type(curves) ~= "table" or #curves == 0 then
      error(fmt("%s: option 'curves' (a list of {x=, y=}) or 'rows' is required", fname), 2)
    end
  end
  local body = decorations(fname, o)
  if o.rows ~= nil and o.xrange == nil then
    -- a little room left and right for the end points and their error bars
    local lo, hi = math.huge, -math.huge
    for _, c in ipairs(curves) do
      for _, x in ipairs(c.x) do if x < lo then lo = x end if x > hi then hi = x end end
    end
    if hi > lo then
      local pad = (hi - lo) * 0.03
      body[#body + 1] = fmt("set xrange [%s:%s]", num(lo - pad), num(hi + pad))
    end
  end
  local plots = {}
  local marks = kind == "dumb" and markers(curves) or {}
  for i, c in ipairs(curves) do
    if type(c) ~= "table" or type(c.x) ~= "table" or type(c.y) ~= "table" then
      error(fmt("%s: curve %d must be {x = {...}, y = {...}}", fname, i), 2)
    end
    if #c.x ~= #c.y then
      error(fmt("%s: curve %d: x has %d values but y has %d", fname, i, #c.x, #c.y), 2)
    end
    if #c.x == 0 then error(fmt("%s: curve %d has no points", fname, i), 2) end
    local lines = { fmt("$d%d << EOD", i) }
    for k = 1, #c.x do
      if c.yerr then lines[#lines + 1] = num(c.x[k]) .. " " .. num(c.y[k]) .. " " .. num(c.yerr[k])
      else lines[#lines + 1] = num(c.x[k]) .. " " .. num(c.y[k]) end
    end
    lines[#lines + 1] = "EOD"
    body[#body + 1] = concat(lines, "\n")
    local t = c.title and ("title " .. gpq(c.title)) or "notitle"
    local st = c.yerr and "yerrorlines" or (c.style or style)
    local pt = marks[i] and st ~= "lines" and fmt(" pt %s", gpq(marks[i])) or ""
    plots[#plots + 1] = fmt("$d%d using 1:2%s with %s%s %s", i, c.yerr and ":3" or "", st, pt, t)
  end
  for i, h in ipairs(o.hlines or {}) do
    local y = type(h) == "number" and h or (type(h) == "table" and h.y)
    if type(y) ~= "number" then error(fmt("%s: hlines[%d] must be a number or {y=, title=}", fname, i), 2) end
    local t = type(h) == "table" and h.title and ("title " .. gpq(h.title)) or "notitle"
    plots[#plots + 1] = fmt("%s with lines dashtype 2 lc rgb 'gray40' %s", num(y), t)
  end
  body[#body + 1] = "plot " .. concat(plots, ", \\\n     ")
  local text = concat(body, "\n")
  if o.wait == false then
    local jobs, first = start_all(fname, text, kinds, files, size)
    for _, j in ipairs(jobs) do j.lvl = 0 end   -- raised by p:wait(), where the caller's line is unknown
    return setmetatable({ jobs = jobs, first = first, list = type(o.file) == "table" }, pending)
  end
  if type(o.file) == "table" then
    local jobs, first = start_all(fname, text, kinds, files, size)
    return finish_all(jobs, first)
  end
  local r = finish(start(fname, text, kind, o.file, size))
  if kind == "dumb" and o.print ~= false then
    io.write(r, r:sub(-1) == "\n" and "" or "\n"); io.stdout:flush()
    return                                   -- nothing, so the session prints nothing after it
  end
  return r
end

local known_series = { t0 = 1, t1 = 1, file = 1, size = 1, title = 1, print = 1, xlabel = 1, ylabel = 1,
  xrange = 1, yrange = 1 }

-- plot.series(res, names [, opts]): recorded time histories of a result
-- (res:series), wheel forces in kN.  opts: t0, t1 (s), file, size, title, print.
function M.series(res, names, o)
  local fname = "plot.series"
  if type(names) == "string" then names = { names } end
  if type(names) ~= "table" or #names == 0 then
    error(fmt("%s: argument 'names' must be a column name or a list of them (\"F2L\", ...)", fname), 2)
  end
  o = o or {}
  if type(o) ~= "table" then error(fmt("%s: argument 'opts' must be a table (got %s)", fname, type(o)), 2) end
  check_options(fname, o, known_series)
  local okres = pcall(function() return res.series end)
  if not okres or (type(res) ~= "table" and type(res) ~= "userdata") then
    error(fmt("%s: argument 'res' must be a simulation result (got %s)", fname, type(res)), 2)
  end
  local t0, t1 = o.t0 or -math.huge, o.t1 or math.huge
  if type(t0) ~= "number" or type(t1) ~= "number" or not (t1 > t0) then
    error(fmt("%s: options 't0' and 't1' must be times in s with t0 < t1", fname), 2)
  end
  local ok, t = pcall(res.series, res, "t")
  if not ok then error(fmt("%s: %s", fname, tostring(t)), 2) end
  -- what each column is, from the vehicle's own names (any layout)
  local kinds = {}
  for _, w in ipairs(res.wheels or {}) do kinds["F" .. w.name] = "force" end
  for _, l in ipairs(res.suspension or {}) do kinds["D" .. l.name] = "compression" end
  local okp, points = pcall(function() return res.points end)   -- (results before ride comfort had none)
  for _, p in ipairs(okp and points or {}) do kinds["A" .. p.name] = "acceleration" end
  local labels = { force = "wheel force (kN)", compression = "suspension compression (m)", z = "bounce (m)",
    theta = "pitch (rad)", phi = "roll (rad)", acceleration = "vertical acceleration (m/s^2)" }
  local curves, ylabels, seen = {}, {}, {}
  for i, name in ipairs(names) do
    local sok, s = pcall(res.series, res, name)
    if not sok then error(fmt("%s: %s", fname, tostring(s)), 2) end
    local kind = kinds[name] or (type(name) == "string" and name:match("%.(%a+)$"))
    if not kind and not next(kinds) and type(name) == "string" then   -- a stand-in without names
      kind = ({ F = "force", D = "compression", A = "acceleration" })[name:sub(1, 1)]
    end
    local force = kind == "force"
    if labels[kind] and not seen[kind] then seen[kind] = true; ylabels[#ylabels + 1] = labels[kind] end
    local c = { x = {}, y = {}, title = name }
    for k = 1, #t do
      local tk = t[k]
      if tk >= t0 and tk <= t1 then
        c.x[#c.x + 1] = tk
        c.y[#c.y + 1] = force and s[k] / 1000 or s[k]
      end
    end
    curves[i] = c
  end
  local opts = { curves = curves, file = o.file, size = o.size, title = o.title, print = o.print,
    xlabel = o.xlabel or "time (s)", ylabel = o.ylabel or (#ylabels > 0 and concat(ylabels, ", ") or nil),
    style = "lines", yrange = o.yrange, xrange = o.xrange }
  return M.curves(opts)
end

-- plot.frf{t1, t2, ..., speed=, output=, which=, input=, fmin=, fmax=, n=,
--          friction=, phase=, file=, labels=, title=, size=, print=}: the
-- magnitude of the wheel or axle force response (t:frf) against frequency,
-- log axes; phase = true draws the phase too (a second file, NAME_phase.EXT)
local known_frf = { speed = 1, output = 1, which = 1, input = 1, fmin = 1, fmax = 1, n = 1, friction = 1, phase = 1,
  file = 1, labels = 1, title = 1, size = 1, print = 1 }
function M.frf(o)
  local fname = "plot.frf"
  if type(o) ~= "table" then error(fmt("%s: argument must be a table {truck, ..., speed = km/h} (got %s)", fname, type(o)), 2) end
  for k in pairs(o) do
    if type(k) ~= "number" and not known_frf[k] then
      local names = {}
      for n in pairs(known_frf) do names[#names + 1] = n end
      table.sort(names)
      error(fmt("%s: unknown option '%s' (options: %s)", fname, tostring(k), concat(names, " ")), 2)
    end
  end
  if #o == 0 then error(fmt("%s: give at least one truck: plot.frf{t, speed = 72}", fname), 2) end
  if type(o.speed) ~= "number" then error(fmt("%s: option 'speed' (km/h) is required", fname), 2) end
  if o.file ~= nil and type(o.file) ~= "string" then   -- (the phase file's name is made from it)
    error(fmt("%s: option 'file' must be a file name ending in .png or .svg (got %s)", fname, got(o.file)), 2)
  end
  local output = o.output or "axles"
  local mag, ph = {}, {}
  for i, t in ipairs(o) do
    local ok, h = pcall(function()
      return t:frf { speed = o.speed, output = output, input = o.input, fmin = o.fmin or 0.5, fmax = o.fmax or 30,
                     n = o.n or 300, friction = o.friction }
    end)
    if not ok then error(fmt("%s: truck %d: %s", fname, i, tostring(h):gsub("^[^:]*:%d+: ", "")), 2) end
    local list = h[output]
    local which = o.which
    if which == nil then
      which = {}
      for k, e in ipairs(list) do if output == "axles" or e.side == "L" then which[#which + 1] = k end end
    end
    local label = o.labels and o.labels[i] or (#o > 1 and ("truck " .. i) or nil)
    for _, k in ipairs(which) do
      local e = list[k]
      if not e then error(fmt("%s: truck %d has no %s %s (option 'which')", fname, i, output == "axles" and "axle" or "wheel", tostring(k)), 2) end
      local title = (label and (label .. ", ") or "") .. (output == "axles" and "axle " or "wheel ") .. e.name
      local c, p = { x = h.f, y = {}, title = title }, { x = h.f, y = {}, title = title }
      for j, m in ipairs(e.mag) do c.y[j] = m / 1000; p.y[j] = e.phase[j] * 180 / math.pi end
      mag[#mag + 1], ph[#ph + 1] = c, p
    end
  end
  local common = { file = o.file, size = o.size, print = o.print, style = "lines", logx = true,
    xrange = { o.fmin or 0.5, o.fmax or 30 },
    xlabel = "frequency (Hz)" }
  local function with(t) local c = {}; for k, v in pairs(common) do c[k] = v end; for k, v in pairs(t) do c[k] = v end; return c end
  local r = M.curves(with { curves = mag, logy = true, ylabel = "force per road height (kN/m)",
    title = o.title or fmt("wheel force response at %g km/h (%s input)", o.speed, o.input or "both") })
  if not o.phase then return r end
  local pfile = o.file and (o.file:gsub("(%.%w+)$", "_phase%1"))
  local rp = M.curves(with { curves = ph, file = pfile, ylabel = "phase (deg)", yrange = { -180, 180 },
    title = (o.title or fmt("wheel force response at %g km/h", o.speed)) .. ", phase" })
  return r, rp
end

-- plot.fleet{fleet_result, what = "weighted" | "repeatability", file =, ...}:
-- W(x) along the road with its 95th percentiles, or the repeatability matrix
-- as a heat map (lua/fleet.lua draws them; the heat map through run here)
function M.fleet(o)
  return require("vrsh.fleet_result").plot(o, function(body, file, size, title)
    local kind = output_kind("plot.fleet", file)
    local sz = check_size("plot.fleet", size, kind)
    local r = finish(start("plot.fleet", "set title " .. gpq(title) .. "\n" .. body, kind, file, sz))
    if kind == "dumb" then io.write(r); io.stdout:flush(); return nil end
    return r
  end)
end

-- plot.roadfriendly(result [, opts]): the transient of t:roadfriendly with its
-- peaks and envelope (lua/roadfriendly.lua draws it)
function M.roadfriendly(r, o) return require("vrsh.roadfriendly").plot(r, o) end

-- plot.iri(r [, opts]): the IRI of a road along it, segment by segment
-- (r:iri{segment =}), left and right as steps, with the whole-road values
-- as dashed lines.  opts: segment (m or "0.1mi", default 100), file, size,
-- title, yrange, print.
local known_iri = { segment = 1, file = 1, size = 1, title = 1, yrange = 1, print = 1 }
function M.iri(r, o)
  local fname = "plot.iri"
  local mt = getmetatable(r)
  if type(r) ~= "userdata" or type(mt) ~= "table" or mt.__name ~= "vrsh.road" then
    error(fmt("%s: argument 1 must be a road (got %s)", fname, got(r)), 2)
  end
  o = o or {}
  if type(o) ~= "table" then error(fmt("%s: argument 2 must be a table of options (got %s)", fname, got(o)), 2) end
  check_options(fname, o, known_iri)
  local ok, rows = pcall(r.iri, r, { segment = o.segment or 100 })
  local ok2, whole
  if ok then ok2, whole = pcall(r.iri, r) end
  if not ok or not ok2 then
    error(fmt("%s: %s", fname, tostring(ok and whole or rows):gsub("^road:iri: ", "")), 2)
  end
  local curves, len = {}, rows[#rows].to
  for t, side in ipairs { "left", "right" } do
    local c = { x = {}, y = {}, title = side, style = "lines lc " .. t }
    for _, s in ipairs(rows) do
      c.x[#c.x + 1] = s.from; c.y[#c.y + 1] = s[side]
      c.x[#c.x + 1] = s.to; c.y[#c.y + 1] = s[side]
    end
    curves[t] = c
    -- the whole road's value, dashed in the track's colour
    curves[t + 2] = { x = { 0, len }, y = { whole[side], whole[side] }, style = "lines dashtype 2 lc " .. t,
                      title = fmt("%s, whole road %.3g", side, whole[side]) }
  end
  local seg = rows[2] and (rows[1].to - rows[1].from) or rows[1].to
  return M.curves { curves = curves, style = "lines", file = o.file, size = o.size, print = o.print, yrange = o.yrange,
    xlabel = "distance (m)", ylabel = "IRI (m/km)",
    title = o.title or fmt("IRI by %s m segment (whole road: left %.3g, right %.3g, mean %.3g m/km)", report.number(seg),
                           whole.left, whole.right, whole.mean) }
end

return M
