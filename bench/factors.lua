-- bench/factors.lua [OUT]: every factor of every library vehicle on four
-- roads at two speeds, printed to 17 digits (or written to OUT): a
-- fingerprint of the model's numbers, for comparing two builds (see
-- bench/RESULTS.md, the friction smoothing).  compare: vrsh bench/factors.lua
-- a.txt; (new build) vrsh bench/factors.lua b.txt; vrsh bench/factors.lua a.txt b.txt
local a, b = ...
local FIELDS = { "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" }
local function fingerprint()
  local out = {}
  for _, v in ipairs(truck.library()) do
    local t = truck.new(v.name)
    for _, cls in ipairs { "B", "D" } do
      for seed = 1, 2 do
        local r = road.iso8608 { class = cls, length = 400, seed = seed }
        for _, speed in ipairs { 40, 90 } do
          local res = simulate(t, r, { speed = speed, record = false })
          for _, set in ipairs { "wheels", "axles" } do
            for i, s in ipairs(res[set]) do
              for _, f in ipairs(FIELDS) do
                out[#out + 1] = string.format("%s %s%d %d %s %s %s %.17g", v.name, cls, seed, speed, set, i, f, s[f])
              end
            end
          end
        end
      end
    end
  end
  return out
end
if a and b then
  local function read(p)
    local m = {}
    for line in io.lines(p) do local k, x = line:match("^(.*) (%S+)$"); m[k] = tonumber(x) end
    return m
  end
  local A, B = read(a), read(b)
  local worst, where, n = 0, "", 0
  for k, x in pairs(A) do
    local y = B[k]
    assert(y, "missing in " .. b .. ": " .. k)
    n = n + 1
    local d = (x == y) and 0 or math.abs(x - y) / math.max(math.abs(x), 1e-300)
    if d > worst then worst, where = d, k end
  end
  print(string.format("%d factors; largest relative difference %.3g (%s)", n, worst, where))
else
  local lines = fingerprint()
  if a then
    local f = assert(io.open(a, "w"))
    f:write(table.concat(lines, "\n"), "\n")
    f:close()
  else
    print(table.concat(lines, "\n"))
  end
end
