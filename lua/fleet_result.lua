-- fleet_result.lua — the Lua side of fleet.run (src/l_fleet.c computes): the
-- result's methods (fleet:csv) and printing, and plot.fleet.
local M = {}
local fmt = string.format

local methods = {}

-- fleet:csv(path): one row per bin, x and each track's A(x) and W(x); written
-- whole or not at all (report.csv)
function methods.csv(f, path)
  if type(path) ~= "string" then error("fleet:csv: argument must be a file name", 2) end
  local rows = {}
  for i, x in ipairs(f.x) do
    rows[i] = { x = x, aggregate_left = f.left.aggregate[i], weighted_left = f.left.weighted[i],
                aggregate_right = f.right.aggregate[i], weighted_right = f.right.weighted[i] }
  end
  return require("vrsh.report").csv(rows, path, { "x", "aggregate_left", "weighted_left", "aggregate_right", "weighted_right" })
end

local mt = {
  __name = "vrsh.fleet",
  __index = methods,
  __tostring = function(f)
    local r = f.repeatability
    local l = {
      fmt("fleet: %d passes, %d bins of %g m (%.0f m of road crossed by every wheel)", f.npasses, #f.x, f.dx, #f.x * f.dx),
      fmt("  %-6s %8s %8s %8s %13s", "track", "nu", "W p95", "W max", "p95 / mean"),
    }
    for _, s in ipairs { "left", "right" } do
      local t = f[s]
      l[#l + 1] = fmt("  %-6s %8.4f %8.4f %8.4f %13.4f", s, t.nu, t.weighted_p95, t.weighted_max, t.concentration)
    end
    l[#l + 1] = fmt("  spatial repeatability: mean correlation %.3f over %d pairs of the first %d passes",
      r.mean, r.pairs, r.of_passes)
    return table.concat(l, "\n")
  end,
}

function M.wrap(f) return setmetatable(f, mt) end

-- plot.fleet{fleet, file =, size =, title =, print =, what = "weighted" | "repeatability"}
function M.plot(o, image)
  if type(o) ~= "table" or getmetatable(o[1]) ~= mt then
    error("plot.fleet: argument must be {fleet_result, file = ...} (a result of fleet.run)", 2)
  end
  local f, plot = o[1], require("vrsh.plot")
  if o.what == "repeatability" then
    -- the pair matrix as a heat map, straight through gnuplot
    local m = f.repeatability.matrix
    local lines = { "$m << EOD" }
    for i = 1, #m do
      local row = {}
      for j = 1, #m do row[j] = m[i][j] ~= m[i][j] and "NaN" or fmt("%.4f", m[i][j]) end
      lines[#lines + 1] = table.concat(row, " ")
    end
    lines[#lines + 1] = "EOD"
    lines[#lines + 1] = "set xlabel 'pass'; set ylabel 'pass'; set cbrange [-1:1]; set palette rgb 33,13,10"
    lines[#lines + 1] = "plot $m matrix with image notitle"
    return image(table.concat(lines, "\n"), o.file, o.size,
      o.title or "spatial repeatability: correlation of the passes' forces")
  end
  local curves = {}
  for _, s in ipairs { "left", "right" } do
    curves[#curves + 1] = { x = f.x, y = f[s].weighted, title = "W(x), " .. s .. " track", style = "lines" }
  end
  local hl = { { y = f.left.weighted_p95, title = fmt("p95 left %.3f", f.left.weighted_p95) },
               { y = f.right.weighted_p95, title = fmt("p95 right %.3f", f.right.weighted_p95) },
               { y = 1, title = "static" } }
  return plot.curves { curves = curves, hlines = hl, file = o.file, size = o.size, print = o.print, style = "lines",
    xlabel = "road position (m)", ylabel = "weighted aggregate force W (4th power, static = 1)",
    title = o.title or fmt("where the damage lands: %d passes", f.npasses) }
end

return M
