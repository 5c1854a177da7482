-- scenario.lua — the command line every scenario script shares:
--   vrsh scenarios/NAME.lua [DIR] [--quick] [--KEY=N ...] [-h]
-- scenario.options(name, argv, spec) reads it.  spec.full and spec.quick are
-- the two sets of defaults (tables of any fields); spec.numbers names the
-- numeric options a user may set, each {integer = bool, min = number}; the
-- result is a copy of the chosen defaults with the options given laid over
-- it, plus dir (spec.dir or results/NAME, created), quick (boolean),
-- workers (nil: every core) and formats (png; png and svg in the full form).
-- A bad command line prints "vrsh: why" and the usage and exits with status
-- 2; -h prints the usage and exits 0.
local paper = require "vrsh.paper"
local fmt = string.format

local M = {}

local function parse(name, argv, spec)
  local numbers = spec.numbers or {}
  local dir, isquick, given = nil, false, {}
  for i = 1, #(argv or {}) do
    local a = argv[i]
    local key = a:match("^%-%-(%w+)=")
    if a == "--quick" then isquick = true
    elseif key and (numbers[key] or key == "workers") then
      local n = numbers[key] or { integer = true, min = 1 }
      given[key] = paper.number_option(name, a, n.integer, n.min)
    elseif a == "-h" or a == "--help" then print(spec.usage); os.exit(0)
    elseif a:sub(1, 1) == "-" then error(fmt("%s: unknown option '%s'\n%s", name, a, spec.usage), 0)
    elseif dir == nil then dir = a
    else error(fmt("%s: more than one output directory ('%s', '%s')", name, dir, a), 0) end
  end
  local cfg = {}
  for k, v in pairs(isquick and spec.quick or spec.full) do cfg[k] = v end
  for k, v in pairs(given) do cfg[k] = v end
  cfg.quick = isquick
  cfg.dir = dir or spec.dir or ("results/" .. name)
  cfg.formats = isquick and { "png" } or { "png", "svg" }
  paper.mkdir(cfg.dir, name)
  return cfg
end

function M.options(name, argv, spec)
  return paper.cli(argv, name, function(a, n) return parse(n, a, spec) end)
end

return M
