-- report.lua — result tables as text, CSV and JSON (require "vrsh.report",
-- global `report`).  A "row table" is a list of records (string keys) or of
-- arrays (positional values); every file is written to a temporary file in
-- the same directory and renamed into place, so an error never leaves a
-- half-written file.  Errors raise, with the function's name in the message.
local M = {}

local fmt, concat, sort = string.format, table.concat, table.sort
local mtype, huge = math.type, math.huge

-- Numbers ------------------------------------------------------------------

local function isnan(v) return v ~= v end

-- the shortest form that reads back exactly: vrsh.shortest (in C: a CSV or a
-- plot of 45 000 numbers took 0.2 s in Lua)
local shortest = vrsh.shortest
function M.number(v)
  if type(v) ~= "number" then error(fmt("report.number: argument must be a number (got %s)", type(v)), 2) end
  return shortest(v)
end

-- a number for reading: `digits` significant digits, no exponent for
-- magnitudes in [1e-3, 1e9), integers as integers
local function readable(v, digits)
  if mtype(v) == "integer" then return fmt("%d", v) end
  if isnan(v) then return "nan" end
  if v == huge then return "inf" elseif v == -huge then return "-inf" end
  if v == math.floor(v) and math.abs(v) < 1e15 then return fmt("%.0f", v) end
  local a = math.abs(v)
  if a >= 1e-3 and a < 1e9 then
    local dec = digits - 1 - math.floor(math.log(a, 10))
    if dec < 0 then dec = 0 end
    local s = fmt("%." .. dec .. "f", v)
    if s:find("%.") then s = s:gsub("0+$", ""):gsub("%.$", "") end
    return s
  end
  return fmt("%." .. digits .. "g", v)
end

-- Columns ------------------------------------------------------------------

local function is_sequence(t) return type(t) == "table" and rawget(t, 1) ~= nil end
local function scalar(v)
  local ty = type(v)
  return ty == "number" or ty == "string" or ty == "boolean"
end

local function check_rows(fname, rows)
  if type(rows) ~= "table" then
    error(fmt("%s: argument 'rows' must be a list of rows (got %s)", fname, type(rows)), 3)
  end
  for i = 1, #rows do
    if type(rows[i]) ~= "table" then
      error(fmt("%s: row %d must be a table (got %s)", fname, i, type(rows[i])), 3)
    end
  end
end

-- The columns of a row table: rows.columns when set; for records the union of
-- their keys with scalar values, sorted; for arrays the positions 1..n.  With
-- `all`, rows.columns comes first and every other scalar key follows, sorted.
function M.columns(rows, all)
  local given = type(rows) == "table" and type(rows.columns) == "table" and rows.columns or nil
  if given and not all then return given end
  local seen, cols, n = {}, {}, 0
  for _, c in ipairs(given or {}) do seen[c] = true end
  for i = 1, #rows do
    local r = rows[i]
    if is_sequence(r) then
      if #r > n then n = #r end
    else
      for k, v in pairs(r) do
        if type(k) == "string" and scalar(v) and not seen[k] then seen[k] = true; cols[#cols + 1] = k end
      end
    end
  end
  sort(cols)
  if n > 0 and not given then for i = 1, n do table.insert(cols, i, i) end end
  if given then
    local out = {}
    for i, c in ipairs(given) do out[i] = c end
    for _, c in ipairs(cols) do out[#out + 1] = c end
    return out
  end
  return cols
end

-- normalise a column list into {key=, title=, fmt=} specs
local function specs(fname, rows, columns, all)
  columns = columns or M.columns(rows, all)
  if type(columns) ~= "table" then
    error(fmt("%s: argument 'columns' must be a list of column names (got %s)", fname, type(columns)), 3)
  end
  for k in pairs(columns) do
    if math.type(k) ~= "integer" or k < 1 or k > #columns then
      error(fmt("%s: argument 'columns' must be a list of column names (got a table with the key '%s')", fname,
        tostring(k)), 3)
    end
  end
  local out = {}
  for i, c in ipairs(columns) do
    local s
    if type(c) == "string" or type(c) == "number" then
      s = { key = c, title = tostring(c) }
    elseif type(c) == "table" and (c.key or c[1]) then
      local key = c.key or c[1]
      s = { key = key, title = c.title or tostring(key), fmt = c.fmt }
    else
      error(fmt("%s: column %d must be a name or {key, title=, fmt=} (got %s)", fname, i, type(c)), 3)
    end
    if s.fmt ~= nil and type(s.fmt) ~= "string" and type(s.fmt) ~= "function" then
      error(fmt("%s: column '%s': 'fmt' must be a format string or a function", fname, s.title), 3)
    end
    out[i] = s
  end
  return out
end

local function cell(row, spec, pos)
  if is_sequence(row) then
    local v = row[spec.key]
    if v == nil and type(spec.key) ~= "number" then v = row[pos] end
    return v
  end
  return row[spec.key]
end

-- Files ---------------------------------------------------------------------

local counter = 0
-- write(path, data): data is a string or a list of strings; written to
-- PATH.tmp.* beside PATH and renamed over it.  Raises "<fname>: ..." on error.
function M.write(path, data, fname)
  fname = fname or "report.write"
  if type(path) ~= "string" or path == "" then
    error(fmt("%s: argument 'path' must be a file name (got %s)", fname, tostring(path)), 2)
  end
  counter = counter + 1
  local tmp = fmt("%s.tmp%06d%d", path, math.random(0, 999999), counter)
  local f, err = io.open(tmp, "wb")
  if not f then
    -- io.open's message starts with the temporary's name: the user gave PATH
    if err:sub(1, #tmp + 2) == tmp .. ": " then err = err:sub(#tmp + 3) end
    error(fmt("%s: cannot write '%s': %s", fname, path, err), 2)
  end
  local ok, werr = true, nil
  if type(data) == "table" then
    for i = 1, #data do
      ok, werr = f:write(data[i]); if not ok then break end
    end
  else
    ok, werr = f:write(data)
  end
  local cok, cerr = f:close()
  if ok and not cok then ok, werr = false, cerr end
  if ok then
    local rok, rerr = os.rename(tmp, path)
    if rok then return path end
    werr = rerr
  end
  os.remove(tmp)
  error(fmt("%s: cannot write '%s': %s", fname, path, tostring(werr)), 2)
end

-- Text tables ---------------------------------------------------------------

local function text_of(v, spec, digits)
  if v == nil then return "" end
  if spec.fmt then
    if type(spec.fmt) == "function" then return tostring(spec.fmt(v)) end
    if type(v) == "number" then return fmt(spec.fmt, v) end
  end
  if type(v) == "number" then return readable(v, digits) end
  return tostring(v)
end

-- report.table(rows [, columns [, opts]]) -> string: an aligned text table,
-- numbers right-aligned.  opts: title (a line above), digits (significant
-- digits of numbers, default 4).
function M.table(rows, columns, opts)
  check_rows("report.table", rows)
  if opts == nil and type(columns) == "table" and columns[1] == nil and next(columns) ~= nil then
    opts, columns = columns, nil   -- report.table(rows, {title=...})
  end
  opts = opts or {}
  if type(opts) ~= "table" then error(fmt("report.table: argument 'opts' must be a table {title =, digits =} (got %s)", type(opts)), 2) end
  for k in pairs(opts) do
    if k ~= "title" and k ~= "digits" then
      error(fmt("report.table: unknown option '%s' (options: title digits)", tostring(k)), 2)
    end
  end
  local digits = opts.digits or 4
  if mtype(digits) ~= "integer" or digits < 1 or digits > 17 then
    error(fmt("report.table: option 'digits' must be an integer in 1..17 (got %s)", tostring(digits)), 2)
  end
  local cols = specs("report.table", rows, columns)
  local width, right, cells = {}, {}, {}
  local function w(s) return utf8.len(s) or #s end   -- characters, not bytes ("ν", "±")
  for j, c in ipairs(cols) do width[j] = w(c.title); right[j] = true end
  for i, r in ipairs(rows) do
    local line = {}
    for j, c in ipairs(cols) do
      local v = cell(r, c, j)
      local s = text_of(v, c, digits)
      if v ~= nil and type(v) ~= "number" then right[j] = false end
      line[j] = s
      if w(s) > width[j] then width[j] = w(s) end
    end
    cells[i] = line
  end
  local function pad(s, j)
    local gap = string.rep(" ", width[j] - w(s))
    return right[j] and gap .. s or s .. gap
  end
  local out = {}
  if opts.title then out[#out + 1] = tostring(opts.title) end
  local head, rule = {}, {}
  for j, c in ipairs(cols) do head[j] = pad(c.title, j); rule[j] = string.rep("-", width[j]) end
  out[#out + 1] = (concat(head, "  "):gsub("%s+$", ""))
  out[#out + 1] = concat(rule, "  ")
  for _, line in ipairs(cells) do
    local l = {}
    for j = 1, #cols do l[j] = pad(line[j], j) end
    out[#out + 1] = (concat(l, "  "):gsub("%s+$", ""))
  end
  return concat(out, "\n") .. "\n"
end

-- report.print(rows [, columns [, opts]]): writes report.table(...) to stdout
function M.print(rows, columns, opts)
  io.write(M.table(rows, columns, opts))
  io.stdout:flush()
end

-- CSV -------------------------------------------------------------------------

local function csv_field(v)
  if v == nil then return "" end
  if type(v) == "number" then return shortest(v) end
  local s = tostring(v)
  if s:find('[,"\r\n]') or s:find("^%s") or s:find("%s$") then
    s = '"' .. s:gsub('"', '""') .. '"'
  end
  return s
end

-- report.csv(rows [, path [, columns]]) -> path, or the CSV text when path
-- is nil.  Default columns: rows.columns first, then every other scalar key.  Numbers are written exactly (shortest round-trip form); NaN and
-- infinities as nan, inf, -inf; fields with commas, quotes or line breaks
-- are quoted (RFC 4180).
function M.csv(rows, path, columns)
  check_rows("report.csv", rows)
  if type(path) == "table" and columns == nil then path, columns = nil, path end
  local cols = specs("report.csv", rows, columns, true)
  local lines, head = {}, {}
  for j, c in ipairs(cols) do head[j] = csv_field(c.title) end
  lines[1] = concat(head, ",") .. "\n"
  for i, r in ipairs(rows) do
    local l = {}
    for j, c in ipairs(cols) do l[j] = csv_field(cell(r, c, j)) end
    lines[i + 1] = concat(l, ",") .. "\n"
  end
  if path == nil then return concat(lines) end
  return M.write(path, lines, "report.csv")
end

-- JSON ------------------------------------------------------------------------

local escapes = { ['"'] = '\\"', ['\\'] = '\\\\', ['\b'] = '\\b', ['\f'] = '\\f',
                  ['\n'] = '\\n', ['\r'] = '\\r', ['\t'] = '\\t' }

local function json_string(s)
  if not s:find('[%c"\\\128-\255]') then return '"' .. s .. '"' end   -- plain ASCII: as is
  local body = s:gsub('[%c"\\]', function(c)
    return escapes[c] or fmt("\\u%04x", c:byte())
  end)
  if not utf8.len(body) then
    -- invalid UTF-8: keep the valid sequences, escape stray bytes as Latin-1
    local out, i, n = {}, 1, #body
    while i <= n do
      local ok, cp = pcall(utf8.codepoint, body, i)
      if ok then
        local ch = utf8.char(cp); out[#out + 1] = ch; i = i + #ch
      else
        out[#out + 1] = fmt("\\u%04x", body:byte(i)); i = i + 1
      end
    end
    body = concat(out)
  end
  return '"' .. body .. '"'
end

local function result_table(v)
  -- a simulation result (userdata): its scalar and table fields
  local t = {}
  for _, k in ipairs { "speed", "duration", "distance", "warmup", "cover", "wheels", "axles", "suspension", "points" } do
    local ok, x = pcall(function() return v[k] end)
    if ok then t[k] = x end
  end
  return t
end

-- where we are, for error messages: trail[d] is the array index (integer)
-- or the object key (string) at depth d; only formatted on error
local function where(trail, depth)
  local p = { "value" }
  for d = 1, depth do
    local k = trail[d]
    p[#p + 1] = math.type(k) == "integer" and ("[" .. k .. "]") or ("." .. k)
  end
  return concat(p)
end

local function encode(v, out, indent, depth, seen, trail)
  local ty = type(v)
  if ty == "nil" then out[#out + 1] = "null"
  elseif ty == "boolean" then out[#out + 1] = tostring(v)
  elseif ty == "number" then
    if v ~= v or v == huge or v == -huge then out[#out + 1] = "null"
    else out[#out + 1] = shortest(v) end
  elseif ty == "string" then out[#out + 1] = json_string(v)
  elseif ty == "table" or (ty == "userdata" and getmetatable(v)
         and (getmetatable(v).__name == "vrsh.result" or getmetatable(v).__tojson)) then
    if ty == "userdata" then
      local mt = getmetatable(v)
      v = mt.__tojson and mt.__tojson(v) or result_table(v)
    end
    if seen[v] then error(fmt("report.json: cycle at %s", where(trail, depth)), 0) end
    seen[v] = true
    local nl, ind, ind1 = "", "", ""
    if indent > 0 then
      nl = "\n"; ind = string.rep(" ", indent * depth); ind1 = string.rep(" ", indent * (depth + 1))
    end
    local n, count, isarray = #v, 0, true
    for k in pairs(v) do
      count = count + 1
      -- a row table's `columns` (display order) is not data: left out
      if not (k == "columns" and n > 0 and type(rawget(v, k)) == "table")
         and (mtype(k) ~= "integer" or k < 1 or k > n) then isarray = false end
    end
    if count == 0 then out[#out + 1] = "[]"
    elseif isarray then
      out[#out + 1] = "["
      for i = 1, n do
        out[#out + 1] = (i > 1 and "," or "") .. nl .. ind1
        trail[depth + 1] = i
        encode(v[i], out, indent, depth + 1, seen, trail)
      end
      out[#out + 1] = nl .. ind .. "]"
    else
      local keys = {}
      for k in pairs(v) do
        local tk = type(k)
        if tk ~= "string" and tk ~= "number" then
          error(fmt("report.json: %s has a %s key (only string and number keys are allowed)", where(trail, depth), tk), 0)
        end
        keys[#keys + 1] = k
      end
      local mixed = false
      for i = 1, #keys do if type(keys[i]) ~= "string" then mixed = true; break end end
      if mixed then
        sort(keys, function(a, b)
          if type(a) == type(b) then return a < b end
          return type(a) == "number"
        end)
      else
        sort(keys)
      end
      out[#out + 1] = "{"
      for i, k in ipairs(keys) do
        local ks = type(k) == "number" and shortest(k) or k
        out[#out + 1] = (i > 1 and "," or "") .. nl .. ind1 .. json_string(ks) .. (indent > 0 and ": " or ":")
        trail[depth + 1] = ks
        encode(v[k], out, indent, depth + 1, seen, trail)
      end
      out[#out + 1] = nl .. ind .. "}"
    end
    seen[v] = nil
  else
    error(fmt("report.json: cannot encode a %s at %s", ty, where(trail, depth)), 0)
  end
end

-- report.json(value [, path [, opts]]) -> path, or the JSON text when path is
-- nil.  Tables with keys 1..n are arrays, others objects with sorted keys;
-- NaN and infinities become null; a row table's `columns` list is left out;
-- opts.indent (default 2; 0 = one line).
function M.json(value, path, opts)
  if type(path) == "table" and opts == nil then path, opts = nil, path end
  opts = opts or {}
  if type(opts) ~= "table" then error(fmt("report.json: argument 'opts' must be a table {indent =} (got %s)", type(opts)), 2) end
  for k in pairs(opts) do
    if k ~= "indent" then error(fmt("report.json: unknown option '%s' (options: indent)", tostring(k)), 2) end
  end
  local indent = opts.indent == nil and 2 or opts.indent
  if mtype(indent) ~= "integer" or indent < 0 or indent > 16 then
    error(fmt("report.json: option 'indent' must be an integer in 0..16 (got %s)", tostring(indent)), 2)
  end
  local out = {}
  local ok, err = pcall(encode, value, out, indent, 0, {}, {})
  if not ok then error(err, 2) end
  out[#out + 1] = "\n"
  if path == nil then return concat(out) end
  return M.write(path, out, "report.json")
end

-- on a cluster only rank 0 writes (vrsh-lua(7), RUNNING ON A CLUSTER): the
-- other ranks compute the same tables and return what rank 0 returns
do
  local v = rawget(_G, "vrsh")
  if v and v.rank and v.rank() ~= 0 then
    local csv, json = M.csv, M.json
    M.print = function() end
    M.write = function(path) return path end
    M.csv = function(rows, path, ...) if path == nil then return csv(rows, path, ...) end return path end
    M.json = function(value, path, ...) if path == nil then return json(value, path, ...) end return path end
  end
end

return M
