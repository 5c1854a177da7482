-- linear.lua — the Lua side of linear analysis (require "vrsh.linear"): how
-- t:modes() prints (a table, one mode a line) and plot.frf.  The numbers are
-- computed in C (src/linear.c, src/l_linear.c).
local M = {}
local fmt = string.format

M.modes_mt = {
  __name = "vrsh.modes",
  __tostring = function(modes)
    local lines = { fmt("%3s %9s %9s %8s  %s", "#", "f Hz", "fd Hz", "zeta", "dominant") }
    for i, m in ipairs(modes) do
      local fd = m.overdamped and "overdamp" or fmt("%9.4f", m.fd)
      lines[#lines + 1] = fmt("%3d %9.4f %9s %8.4f  %s", i, m.f, fd, m.zeta, m.dominant)
    end
    return table.concat(lines, "\n")
  end,
}

return M
