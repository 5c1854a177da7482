-- pending_vehicles_lib.lua — the vehicle library (lua/vehicles/*.lua through
-- lua/vehicles.lua) and what the engine makes of it: every file loads and
-- validates, V.describe gives plain numbers, every vehicle builds with
-- truck.build and truck.new(name) with the static loads of an independent
-- K u = f solve written here (vrsh-model(7), STATIC EQUILIBRIUM), RK4 at 1 ms is inside its
-- stability region (an independent linearisation here), the mirrored road
-- gives mirrored wheel results bit for bit, the quarter truck's steady wheel
-- force on a sine road is its closed-form transfer function, and
-- scenarios/vehicles.lua runs in its quick form.
-- Pending: renamed to tests/test_vehicles_lib.lua once truck.build and library
-- vehicles land in the C engine (it cannot pass before).
local V = require "vrsh.vehicles"

local LIBRARY = { "citybus2", "quarter", "quynh2011", "rigid2", "rigid3", "tractor6" }
local NAME_FIELDS = { name = true, upper = true, lower = true, body = true, track = true }

-- static axle loads (t) and gross weights the files' comments state
local LOADS = {
  quarter = { 5.00 },
  rigid2 = { 7.00, 11.00 },
  citybus2 = { 7.00, 11.00 },
  rigid3 = { 7.53, 9.23, 9.24 },
  tractor6 = { 6.37, 6.97, 6.67, 6.57, 6.66, 6.76 },
  quynh2011 = { 5.23, 7.64, 7.64, 7.68, 7.68 },
}

local function readall(p) local f = io.open(p, "rb"); if not f then return nil end local s = f:read("a"); f:close(); return s end

-- Independent statics and linearisation (vrsh-model(7), FRAME AND KINEMATICS, §4) ---------------------

-- the DOFs of a plain description: index of z, theta, phi per body, and the
-- row of w_B(x, y) = z + (X_B - x) theta + y phi
local function dofs(desc)
  local idx, n, mass = {}, 0, {}
  for _, b in ipairs(desc.bodies) do
    local d = { body = b }
    n = n + 1; d.z = n; mass[n] = b.mass
    if b.Iy then n = n + 1; d.th = n; mass[n] = b.Iy end
    if b.Ix then n = n + 1; d.ph = n; mass[n] = b.Ix end
    idx[b.name] = d
  end
  local function row(bname, x, y)
    local d, r = idx[bname], {}
    for i = 1, n do r[i] = 0 end
    r[d.z] = 1
    if d.th then r[d.th] = d.body.x - x end
    if d.ph then r[d.ph] = y end
    return r
  end
  return idx, n, mass, row
end

local function zeros(n, m)
  local A = {}
  for i = 1, n do A[i] = {} for j = 1, m or n do A[i][j] = 0 end end
  return A
end
local function addouter(A, k, r)
  for i = 1, #r do if r[i] ~= 0 then for j = 1, #r do A[i][j] = A[i][j] + k * r[i] * r[j] end end end
end
local function dot(a, b) local s = 0 for i = 1, #a do s = s + a[i] * b[i] end return s end

-- Gaussian elimination with partial pivoting
local function solve(A, b)
  local n = #b
  local M = zeros(n, n + 1)
  for i = 1, n do for j = 1, n do M[i][j] = A[i][j] end M[i][n + 1] = b[i] end
  for c = 1, n do
    local p = c
    for r = c + 1, n do if math.abs(M[r][c]) > math.abs(M[p][c]) then p = r end end
    M[c], M[p] = M[p], M[c]
    for r = c + 1, n do
      local f = M[r][c] / M[c][c]
      for k = c, n + 1 do M[r][k] = M[r][k] - f * M[c][k] end
    end
  end
  local x = {}
  for i = n, 1, -1 do
    local s = M[i][n + 1]
    for k = i + 1, n do s = s - M[i][k] * x[k] end
    x[i] = s / M[i][i]
  end
  return x
end

-- link rows (J_lower - J_upper) and tyre rows
local function rows(desc)
  local idx, n, mass, row = dofs(desc)
  local G, H = {}, {}
  for e, l in ipairs(desc.links or {}) do
    local ju, jl = row(l.upper, l.x, l.y), row(l.lower, l.x, l.y)
    G[e] = {}
    for i = 1, n do G[e][i] = jl[i] - ju[i] end
  end
  for t, ty in ipairs(desc.tyres) do H[t] = row(ty.body, ty.x, ty.y) end
  return idx, n, mass, G, H
end

-- vrsh-model(7), STATIC EQUILIBRIUM: K u = f, S_e = k Delta(u), F_S = -k xi(u)
local function statics(desc)
  local g = desc.g or 9.81
  local idx, n, _, G, H = rows(desc)
  local K, f = zeros(n), {}
  for e, l in ipairs(desc.links or {}) do addouter(K, l.k or 0, G[e]) end
  for t, ty in ipairs(desc.tyres) do addouter(K, ty.k, H[t]) end
  for i = 1, n do f[i] = 0 end
  local W = 0
  for _, b in ipairs(desc.bodies) do f[idx[b.name].z] = -b.mass * g; W = W + b.mass * g end
  local u = solve(K, f)
  local S, F = {}, {}
  for e, l in ipairs(desc.links or {}) do S[e] = (l.k or 0) * dot(G[e], u) end
  for t, ty in ipairs(desc.tyres) do F[t] = -ty.k * dot(H[t], u) end
  return { links = S, tyres = F, weight = W }
end

local function matmul(A, B)
  local n = #A
  local C = zeros(n)
  for i = 1, n do
    local Ci, Ai = C[i], A[i]
    for k = 1, n do
      local a = Ai[k]
      if a ~= 0 then local Bk = B[k] for j = 1, n do Ci[j] = Ci[j] + a * Bk[j] end end
    end
  end
  return C
end
local function fnorm(A) local s = 0 for i = 1, #A do for j = 1, #A do s = s + A[i][j] ^ 2 end end return math.sqrt(s) end
-- spectral radius: ||A^(2^k)||^(1/2^k), normalised at every squaring
local function specrad(A)
  local P, logr = {}, 0
  for i = 1, #A do P[i] = {} for j = 1, #A do P[i][j] = A[i][j] end end
  for s = 1, 40 do
    local nn = fnorm(P)
    if nn == 0 then return 0 end
    for i = 1, #P do for j = 1, #P do P[i][j] = P[i][j] / nn end end
    logr = logr + math.log(nn) / 2 ^ (s - 1)
    P = matmul(P, P)
  end
  return math.exp(logr + math.log(fnorm(P)) / 2 ^ 40)
end

-- the model linearised at rest, where the friction is stiffest (a damper
-- mu*S/vmu, d tanh = 1/vmu at 0), with or without every bump stop closed:
-- the largest |eigenvalue| and the spectral radius of one RK4 step of dt
local function rk4_stability(desc, dt, bumps)
  local _, n, mass, G, H = rows(desc)
  local st = statics(desc)
  local K, C = zeros(n), zeros(n)
  for e, l in ipairs(desc.links or {}) do
    addouter(K, (l.k or 0) + (bumps and l.kbs or 0), G[e])
    local Ff = l.friction or (l.mu or 0) * st.links[e]
    addouter(C, (l.c or 0) + Ff / (l.vmu or desc.vmu or 0.01), G[e])
  end
  for t, ty in ipairs(desc.tyres) do addouter(K, ty.k, H[t]); addouter(C, ty.c or 0, H[t]) end
  local N = 2 * n
  local A = zeros(N)
  for i = 1, n do
    A[i][n + i] = 1
    for j = 1, n do A[n + i][j] = -K[i][j] / mass[i]; A[n + i][n + j] = -C[i][j] / mass[i] end
  end
  local R, P, hA, fac = zeros(N), zeros(N), zeros(N), 1
  for i = 1, N do R[i][i] = 1; P[i][i] = 1; for j = 1, N do hA[i][j] = dt * A[i][j] end end
  for k = 1, 4 do                    -- R = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24
    P = matmul(P, hA); fac = fac * k
    for i = 1, N do for j = 1, N do R[i][j] = R[i][j] + P[i][j] / fac end end
  end
  return specrad(A), specrad(R)
end

-- The library files --------------------------------------------------------------

test("every library file loads and validates", function()
  local names = V.names()
  check(table.concat(names, " ") == table.concat(LIBRARY, " "), "V.names() = %s", table.concat(names, " "))
  for _, name in ipairs(names) do
    local text = vrsh.embedded("lua/vehicles/" .. name .. ".lua")
    check(text ~= nil, "lua/vehicles/%s.lua is not embedded (Makefile EMBED)", name)
    check(text == readall("lua/vehicles/" .. name .. ".lua"), "%s: the embedded file differs from the tree", name)
    local s = V.spec(name)
    check(s.name == name and #s.description > 10 and #s.source > 10, "%s: name/description/source", name)
    check(V.spec(name) == s, "%s: V.spec caches", name)
    if name == "quynh2011" then
      check(s.builtin == true and s.axles == 5 and #V.params_info(s) == 0, "quynh2011 is the builtin with 5 axles")
    else
      check(not s.builtin, "%s is not builtin", name)
      local info = V.params_info(s)
      check(#info > 0, "%s has parameters", name)
      local defaults = V.defaults(s)
      for _, p in ipairs(info) do
        check(type(p.name) == "string" and type(p.value) == "number" and #p.unit > 0 and #p.meaning > 3
          and #p.source > 5 and (p.rule == ">0" or p.rule == ">=0"), "%s: parameter %s is incomplete", name, tostring(p.name))
        check(defaults[p.name] == p.value, "%s: V.defaults(%s)", name, p.name)
        check(V.check_value(s, p.name, p.value) == nil, "%s: the default of %s breaks its rule", name, p.name)
      end
      for fam, list in pairs(s.families) do
        for _, n in ipairs(list) do check(s.index[n], "%s: family %s names '%s'", name, fam, n) end
      end
    end
  end
  -- the library as truck.library() sees it
  local lib = truck.library()
  check(#lib == #LIBRARY, "truck.library(): %d entries", #lib)
  for i, e in ipairs(V.library()) do
    check(lib[i].name == e.name and lib[i].axles == e.axles and lib[i].description == e.description,
      "truck.library()[%d] = %s, %s axles", i, tostring(lib[i].name), tostring(lib[i].axles))
    check(e.axles == #LOADS[e.name], "%s: %d axles", e.name, e.axles)
  end
  fails("unknown vehicle 'rigid4' %(did you mean 'rigid2'%?; truck.library%(%) lists them%)", V.spec, "rigid4")
  fails("unknown vehicle 'rigid4' %(did you mean 'rigid2'%?", truck.new, "rigid4")
end)

test("bad vehicle files are refused with the file and the element", function()
  local good = readall("lua/vehicles/quarter.lua")
  local function with(old, new)           -- replace the first plain occurrence
    local i, j = good:find(old, 1, true)
    assert(i, "not found: " .. old)
    return good:sub(1, i - 1) .. new .. good:sub(j + 1)
  end
  local f = "lua/vehicles/quarter.lua"
  local cases = {
    { "return {", "return { oops", "^lua/vehicles/quarter%.lua:%d+:" },                     -- syntax
    { "return {", "local x = os.time() return {", "^lua/vehicles/quarter%.lua:%d+: .*global 'os'" }, -- empty environment
    { 'name = "quarter"', 'name = "quarterx"', "name must be 'quarter', the file's name %(got 'quarterx'%)" },
    { 'description =', 'descriptoin = "x", description =', "unknown field 'descriptoin' %(did you mean 'description'%?%)" },
    { '{ "M",  4500,  "kg",    "sprung mass",                               "representative" }',
      '{ "M",  4500,  "kg",    "sprung mass" }', "params%[1%] %('M'%) must have 5 or 6 fields" },
    { '"representative" },', '"representative", ">1" },', "params%[1%] %('M'%): the rule must be \">0\" or \">=0\"" },
    { '{ "M",  4500,', '{ "M",  -4500,', "params%[1%] %('M'%): the default %-4500 breaks its rule >0" },
    { "M = { \"M\" }", "M = { \"Ms\" }", "families%.M%[1%]: 'Ms' is not a parameter %(did you mean 'M'%?%)" },
    { 'mass = "M"', 'mass = "Ms"', "vehicle%.bodies%[1%]%.mass: 'Ms': unknown name 'Ms'" },
    { 'mass = "M"', 'mass = "M +"', "vehicle%.bodies%[1%]%.mass: 'M %+' is not an expression" },
    { 'mass = "M"', 'mass = "\\"M\\""', "vehicle%.bodies%[1%]%.mass: '\"M\"' gave a string, not a number" },
    { 'mass = "M"', 'mass = 4500', "parameter 'M' is not used by the vehicle" },
  }
  for _, c in ipairs(cases) do
    local err = fails(c[3], V.load, with(c[1], c[2]), "quarter")
    check(err:find(f, 1, true) == 1, "the error names the file: %s", err)
  end
  -- the file is data only: no functions, no globals
  fails("vehicle%.g must be a number, a string or a table %(got function%)", V.load, with("g = 9.81, vmu", "g = function() end, vmu"), "quarter")
  check(V.load(good, "quarter").name == "quarter", "the unchanged text loads")
end)

test("V.describe gives plain numbers, V.check_value names the rule", function()
  for _, name in ipairs(LIBRARY) do
    local s = V.spec(name)
    if not s.builtin then
      local d = V.describe(s)
      check(d.name == name, "%s: describe names the vehicle", name)
      local function walk(t, path)
        for k, v in pairs(t) do
          local p = path .. "." .. tostring(k)
          if type(v) == "table" then walk(v, p)
          elseif type(v) == "string" then check(NAME_FIELDS[k], "%s: %s is the string '%s'", name, p, v)
          else check(type(v) == "number" and v == v and math.abs(v) < math.huge, "%s: %s = %s", name, p, tostring(v)) end
        end
      end
      walk(d, name)
      check(V.describe(s) ~= d and V.describe(s).bodies[1] ~= d.bodies[1], "%s: every call gives a fresh table", name)
      -- exact mirror pairs: links and tyres L then R with exactly opposite y
      for _, list in ipairs { d.links or {}, d.tyres } do
        local i = 1
        while i <= #list do
          local e, f = list[i], list[i + 1]
          if e.y ~= 0 then
            check(f and f.y == -e.y and f.x == e.x and e.y > 0, "%s: element '%s' has no mirror right after it", name, e.name)
            i = i + 2
          else
            i = i + 1
          end
        end
      end
    end
  end
  local s = V.spec("rigid2")
  local d = V.describe(s, { a = 3, b = 2.5 })
  check(d.bodies[1].x == 3 and d.bodies[3].x == 5.5 and d.links[3].x == 5.5 and d.tyres[4].x == 5.5, "a, b reach every x")
  check(d.tyres[2].y == -V.defaults(s).bt1, "-bt1")
  fails("vehicle 'rigid2': unknown parameter 'K3' %(did you mean 'K1'%?%)", V.describe, s, { K3 = 1 })
  fails("vehicle 'rigid2': parameter 'M' must be > 0 kg %(got %-1%)", V.describe, s, { M = -1 })
  fails("vehicle 'rigid2': bodies%[3%]%.x: 'a %+ b' gave inf", V.describe, s, { a = 1e308, b = 1e308 })
  fails("vehicle 'quynh2011' is built in", V.describe, V.spec("quynh2011"))
  check(V.check_value(s, "M", -1) == "must be > 0 kg (got -1)", "M = -1: %s", tostring(V.check_value(s, "M", -1)))
  check(V.check_value(s, "C1", 0) == nil, "C1 = 0 is allowed")
  check(V.check_value(s, "mu1", -0.5) == "must be >= 0 (got -0.5)", "mu1: %s", tostring(V.check_value(s, "mu1", -0.5)))
  check(V.check_value(s, "K1", "1e5") == "must be a number (got string)", "K1 string")
  check(V.check_value(s, "K1", math.huge) == "must be a finite number (got inf)", "K1 inf")
  check(V.check_value(s, "K9", 1):find("is not a parameter of vehicle 'rigid2'", 1, true), "K9")
end)

-- Building, statics, stability ----------------------------------------------------

test("every library vehicle builds, with the static loads of K u = f", function()
  for _, name in ipairs(LIBRARY) do
    local t = truck.new(name)
    local s = t:static()
    local d = t:describe()
    local g = d.g or 9.81
    local W = 0
    for _, b in ipairs(d.bodies) do W = W + b.mass * g end
    local sum = 0
    for i, w in ipairs(s.wheels) do
      check(w > 0, "%s: tyre %d static load %g", name, i, w)
      sum = sum + w
    end
    near(sum, W, 1e-9, 0, name .. ": sum of the static loads")
    near(s.total, W, 1e-9, 0, name .. ": static().total")
    local mine = statics(d)
    for i, F in ipairs(mine.tyres) do near(s.tyres[i].force, F, 1e-9, 0, name .. ": tyre " .. d.tyres[i].name) end
    for e, S in ipairs(mine.links) do near(s.links[e].force, S, 1e-9, 1e-6, name .. ": link " .. d.links[e].name) end
    check(#s.axles == #LOADS[name], "%s: %d axles", name, #s.axles)
    for a, P in ipairs(s.axles) do
      near(P / g / 1000, LOADS[name][a], 0, 0.005, name .. ": axle " .. a .. " (t, as the file says)")
      if name ~= "quarter" and name ~= "quynh2011" then
        check(P / g / 1000 <= 11.5, "%s: axle %d carries %.2f t, more than any single axle may (96/53/EC)", name, a, P / g / 1000)
      end
    end
    -- the description is the vehicle, and truck.build of V.describe is truck.new(name)
    if name ~= "quynh2011" then
      local u = truck.build(V.describe(V.spec(name)))
      for i, w in ipairs(u:static().wheels) do check(w == s.wheels[i], "%s: truck.build(V.describe) tyre %d", name, i) end
      local p = t:params()
      for k, v in pairs(V.defaults(V.spec(name))) do check(p[k] == v and t[k] == v, "%s: t.%s", name, k) end
    end
    local r = truck.build(d)
    for i, w in ipairs(r:static().wheels) do check(w == s.wheels[i], "%s: truck.build(t:describe()) tyre %d", name, i) end
  end
end)

test("library parameters: t.NAME, t:scale, errors", function()
  local t = truck.new("rigid2")
  local u = t:scale { KT = 2, M = 0.5 }
  near(u.KT1, 2 * t.KT1, 1e-15); near(u.KT2, 2 * t.KT2, 1e-15); near(u.Iy, 0.5 * t.Iy, 1e-15)
  near(u.K1, t.K1, 0)
  near(u:static().total, (0.5 * 16150 + 700 + 1150) * 9.81, 1e-12)
  t.a = 2.5
  near(t:describe().bodies[1].x, 2.5, 0)
  fails("parameter 'M' must be > 0 kg %(got %-1%)", function() t.M = -1 end)
  near(t.M, 16150, 0)
  local q = truck.new("quarter", { mu = 0.05, K = 8e5 })
  near(q.mu, 0.05, 0); near(q.K, 8e5, 0)
  check(truck.new("quynh2011"):static().total == truck.new():static().total, "quynh2011 is truck.new()")
end)

test("RK4 at 1 ms is inside its stability region for every library vehicle", function()
  for _, name in ipairs(LIBRARY) do
    local d = truck.new(name):describe()
    for _, bumps in ipairs { false, true } do
      local lam, rho = rk4_stability(d, 1e-3, bumps)
      check(lam * 1e-3 < 2.5, "%s: fastest eigenvalue %.1f 1/s (|lambda| dt = %.2f)", name, lam, lam * 1e-3)
      check(rho <= 1, "%s: RK4 at 1 ms amplifies by %.9f per step%s", name, rho, bumps and " (bump stops closed)" or "")
    end
  end
  -- the same linearisation finds the paper's truck's -1570 1/s (vrsh-model(7), NUMERICS)
  local lam = rk4_stability(truck.new():describe(), 1e-3, false)
  near(lam, 1567, 2e-3, 0, "paper's fastest eigenvalue")
end)

-- Runs -------------------------------------------------------------------------

-- the tyre mirrored in y (same body and x, y exactly opposite), or nil
local function mirror_of(d, i)
  local a = d.tyres[i]
  for j, b in ipairs(d.tyres) do
    if j ~= i and b.body == a.body and b.x == a.x and b.y == -a.y and a.y ~= 0 then return j end
  end
  return nil
end

test("the mirrored road gives mirrored wheel results, bit for bit", function()
  local base = road.iso8608 { class = "C", length = 120, seed = 5 }
  local x, left, right = base:samples()
  local r1 = road.profile { x = x, left = left, right = right }
  local r2 = road.profile { x = x, left = right, right = left }
  local flat = {}
  for i = 1, #x do flat[i] = 0 end
  local r3 = road.profile { x = x, left = left, right = flat }
  local factors = { "Fs", "dlc", "kdmin", "kdmax", "kdmax_peak", "nu", "kd_p05", "kd_p95", "liftoff" }
  for _, name in ipairs(LIBRARY) do
    local t = truck.new(name)
    local d = t:describe()
    local res = simulate_batch({ { truck = t, road = r1, speed = 60, record = false },
                                 { truck = t, road = r2, speed = 60, record = false },
                                 { truck = t, road = r3, speed = 60, record = false } })
    local a, b = res[1], res[2]
    local pairs_seen = 0
    for i = 1, #d.tyres do
      local j = mirror_of(d, i)
      if j then
        pairs_seen = pairs_seen + 1
        check(a.wheels[i].side ~= a.wheels[j].side, "%s: tyres %d and %d on one side", name, i, j)
        for _, f in ipairs(factors) do
          check(b.wheels[j][f] == a.wheels[i][f], "%s: wheel %s %s %.17g on the mirrored road, %.17g on the road",
            name, d.tyres[j].name, f, b.wheels[j][f], a.wheels[i][f])
        end
      end
    end
    if pairs_seen == 0 then
      -- the quarter truck runs on the left track only: the right one does not matter
      check(name == "quarter", "%s has no mirrored tyres", name)
      for _, f in ipairs(factors) do check(res[3].wheels[1][f] == a.wheels[1][f], "quarter: %s depends on the right track", f) end
    else
      check(pairs_seen == #d.tyres, "%s: %d of %d tyres have a mirror", name, pairs_seen, #d.tyres)
      for ax = 1, #a.axles do
        for _, f in ipairs(factors) do
          check(b.axles[ax][f] == a.axles[ax][f], "%s: axle %d %s differs on the mirrored road", name, ax, f)
        end
      end
    end
  end
end)

-- The 2-DOF quarter car, sprung mass M on the link (K, C) over the unsprung
-- mass m on the tyre (KT, CT), road r(t), mu = 0, no lift-off:
--   M zs'' = -K (zs - zu) - C (zs' - zu')
--   m zu'' =  K (zs - zu) + C (zs' - zu') + KT (r - zu) + CT (r' - zu')
-- With r = R e^{st}, s = i w, ks = K + C s, kt = KT + CT s:
--   (M s^2 + ks) Zs = ks Zu                      => Zs = ks Zu / (M s^2 + ks)
--   (m s^2 + ks + kt) Zu - ks Zs = kt R          => Zu / R = kt / (m s^2 + kt + ks M s^2 / (M s^2 + ks))
-- and the dynamic wheel force F - F_S = kt (R - Zu) (= s^2 (M Zs + m Zu)), so
--   |F - F_S| / |R| = |kt (1 - Zu/R)|.
local function cplx(a, b) return { a, b or 0 } end
local function cadd(x, y) return { x[1] + y[1], x[2] + y[2] } end
local function csub(x, y) return { x[1] - y[1], x[2] - y[2] } end
local function cmul(x, y) return { x[1] * y[1] - x[2] * y[2], x[1] * y[2] + x[2] * y[1] } end
local function cdiv(x, y)
  local q = y[1] ^ 2 + y[2] ^ 2
  return { (x[1] * y[1] + x[2] * y[2]) / q, (x[2] * y[1] - x[1] * y[2]) / q }
end
local function quarter_gain(p, w)
  local s = cplx(0, w)
  local s2 = cmul(s, s)
  local ks = cadd(cplx(p.K), cmul(cplx(p.C), s))
  local kt = cadd(cplx(p.KT), cmul(cplx(p.CT), s))
  local Ms2 = cmul(cplx(p.M), s2)
  local zu = cdiv(kt, cadd(cadd(cmul(cplx(p.m), s2), kt), cdiv(cmul(ks, Ms2), cadd(Ms2, ks))))
  local h = cmul(kt, csub(cplx(1), zu))
  return math.sqrt(h[1] ^ 2 + h[2] ^ 2)
end

test("quarter truck on a sine road: the closed-form wheel-force amplitude", function()
  local v, A, dx = 20, 1e-3, 0.02                 -- 72 km/h, 1 mm amplitude: no lift-off
  for _, CT in ipairs { 0, 2000 } do
    for _, lambda in ipairs { 10, 2, 1.6 } do     -- 2, 10 and 12.5 Hz: body, between, wheel hop
      local t = truck.new("quarter")
      t.CT = CT
      local p = t:params()
      local f = v / lambda
      local taper, len = 5 * lambda, v * 45.5     -- 40 s of warm-up: the body mode has died out
      local x, h = {}, {}
      for i = 0, math.floor(len / dx) do
        x[i + 1] = i * dx
        local w = x[i + 1] < taper and 0.5 * (1 - math.cos(math.pi * x[i + 1] / taper)) or 1
        h[i + 1] = A * w * math.sin(2 * math.pi * x[i + 1] / lambda)
      end
      local res = simulate(t, road.profile { x = x, h = h }, { speed = v * 3.6, warmup = 40 })
      local time, F = res:series("t"), res:series("F1")
      local Fs = res.wheels[1].Fs
      check(res.wheels[1].liftoff == 0 and res.wheels[1].kdmin > 0.5, "no lift-off")
      -- Fourier coefficients over a whole number of periods of the samples (1 ms)
      local P = math.floor(1 / f / 1e-3 + 0.5)
      local n = math.floor((#time - 1) / P) * P
      local a, b = 0, 0
      for k = #time - n + 1, #time do
        local ph = 2 * math.pi * f * time[k]
        a = a + (F[k] - Fs) * math.sin(ph)
        b = b + (F[k] - Fs) * math.cos(ph)
      end
      local amp = 2 / n * math.sqrt(a * a + b * b)
      near(amp, quarter_gain(p, 2 * math.pi * f) * A, 1e-3, 0, string.format("amplitude at %g Hz, CT %g", f, CT))
    end
  end
end)

-- The scenario -------------------------------------------------------------------

test("scenarios/vehicles.lua --quick", function()
  local dir = tmpname(".d")
  assert(os.execute('mkdir -p "' .. dir .. '"'))
  local chunk = assert(loadfile("scenarios/vehicles.lua"))
  local saved_arg, saved_print = arg, print
  arg = { [0] = "scenarios/vehicles.lua", dir, "--quick" }
  print = function() end
  local ok, rows, axle_rows = pcall(chunk)
  arg, print = saved_arg, saved_print
  local files = {}
  for _, f in ipairs { "vehicles.txt", "vehicles.csv", "vehicles_axles.csv", "vehicles.json" } do files[f] = readall(dir .. "/" .. f) end
  local png = readall(dir .. "/vehicles_esal.png")
  os.execute('rm -rf "' .. dir .. '"')
  if not ok then error(rows, 0) end
  for f, s in pairs(files) do check(s and #s > 100, "%s was not written", f) end
  check(png == nil or png:sub(1, 8) == "\137PNG\r\n\26\n", "vehicles_esal.png is not a PNG")
  check(#rows == #LIBRARY * 2 * 2, "%d rows (vehicles x 2 classes x 2 speeds)", #rows)
  -- ESAL = sum nu_a (P_a / 80 kN)^4 from the per-axle rows, and nu >= 1
  for _, r in ipairs(rows) do
    local esal, esal0 = 0, 0
    for _, ar in ipairs(axle_rows) do
      if ar.vehicle == r.vehicle and ar.class == r.class and ar.speed == r.speed then
        check(ar.nu >= 1 and ar.dlc > 0, "%s axle %d: nu %g, dlc %g", r.vehicle, ar.axle, ar.nu, ar.dlc)
        esal = esal + ar.nu * (ar.load_kN / 80) ^ 4
        esal0 = esal0 + (ar.load_kN / 80) ^ 4
      end
    end
    near(r.esal, esal, 1e-12, 0, r.vehicle .. " ESAL")
    near(r.esal_static, esal0, 1e-12, 0, r.vehicle .. " static ESAL")
    near(r.esal_per_t, r.esal / r.gross_t, 1e-12)
    check(r.wear >= 1, "%s: dynamic wear below static", r.vehicle)
  end
  check(files["vehicles.txt"]:find("tractor6", 1, true) and files["vehicles.txt"]:find("ESAL", 1, true), "vehicles.txt")
end)

test("the manual lists every library vehicle and parameter (tools/vehicles-man.lua)", function()
  local gen = dofile("tools/vehicles-man.lua")
  local f = assert(io.open("man/vrsh-lua.7", "rb")); local man = f:read("a"); f:close()
  local a, b = man:find(gen.BEGIN, 1, true), man:find(gen.END, 1, true)
  check(a and b, "markers of the generated subsection missing")
  local have = man:sub(a, b + #gen.END)
  check(have == gen.page(), "man/vrsh-lua.7 'Library vehicles' is out of date: run vrsh tools/vehicles-man.lua --write")
  for _, n in ipairs(V.names()) do
    local s = V.spec(n)
    for _, p in ipairs(s.params) do check(have:find(".BR " .. p.name .. " ", 1, true), "%s.%s not in the manual", n, p.name) end
  end
end)
