-- init.lua — runs in every vrsh state after the C bindings are installed.
-- Globals that are naturally Lua (help, reports, sweeps, plots) are set here.

-- report, plot, sweep: lua/report.lua, lua/plot.lua, lua/sweep.lua, loaded on
-- first use.  The global is a forwarding proxy that replaces itself with the
-- module when first touched, so `local p = plot` taken early still works.
-- __complete lets TAB complete their names before the first use
-- (tests/test_report.lua checks these lists against the modules).
local lazy_names = {
  report = { "columns", "csv", "json", "number", "print", "table", "write" },
  plot = { "curves", "fleet", "frf", "gnuplot", "iri", "roadfriendly", "series" },
  sweep = { "column", "crossing", "mean_sd", "metrics", "run", "safe_speed", "safe_speeds" },
}
for _, name in ipairs { "report", "plot", "sweep" } do
  local proxy = {}
  local function load()
    local m = require("vrsh." .. name)
    if rawget(_G, name) == proxy then rawset(_G, name, m) end
    return m
  end
  _G[name] = setmetatable(proxy, {
    __index = function(_, k) return load()[k] end,
    __newindex = function(_, k, v) load()[k] = v end,
    __pairs = function() return next, load(), nil end,
    __complete = lazy_names[name],
  })
end

-- help: entries of the embedded manual pages (lua/help.lua), loaded on first
-- use; a callable table so that typing `help` alone says how to use it.
help = setmetatable({}, {
  __call = function(_, ...) return require("vrsh.help").help(...) end,
  __tostring = function() return 'help() lists the topics; help "name" or help(value) shows one entry' end,
  __name = "vrsh.help",
})

-- t:roadfriendly (lua/roadfriendly.lua, loaded on first use): a truck method
-- written in Lua, found by the truck's __index in its __methods
do
  local mt = debug.getregistry()["vrsh.truck"]
  local methods, complete = rawget(mt, "__methods"), rawget(mt, "__complete")
  methods.roadfriendly = function(t, o) return require("vrsh.roadfriendly").run(t, o) end
  complete[#complete + 1] = "roadfriendly"
end

-- the option names TAB completes in an options table (lua/options.lua)
vrsh.options = require "vrsh.options"
