-- tests/ref/vehicle.lua — an independent pure-Lua implementation of the
-- general vehicle model of VEHICLES.md (§1–§6, §7 via paper()), written from
-- the spec only (never from src/*.c), used to check truck.build / simulate.
-- Plain Lua 5.4, no vrsh bindings: runs under lua5.4 or vrsh.
--
--   local V   = dofile("tests/ref/vehicle.lua")
--   local veh = V.build(desc)                      -- §2 (validated, defaulted) + §4
--   local st  = V.static(veh)                      -- §4: links[e].force, tyres[i].force, axles
--   local r   = V.road{ dx = 0.02, left = {...}, right = {...} }   -- natural cubic spline
--   local res = V.simulate(veh, r, { speed = 60, warmup = 1.0005, duration = 4,
--                                    dt = 1e-3, out_dt = 1e-3, record = true })
--   local d   = V.paper(ref.params())              -- §7: the paper's truck as a description
--   V.describe(veh)                                -- the resolved description (plain data)
--
-- Choices where VEHICLES.md leaves room are listed in tests/ref/README.
local V = {}

local huge, floor, abs, sqrt, tanh = math.huge, math.floor, math.abs, math.sqrt, math.tanh
if not tanh then                         -- Lua 5.4 has no math.tanh
  tanh = function(x)
    if x > 20 then return 1 elseif x < -20 then return -1 end
    local e = math.exp(2 * x)
    return (e - 1) / (e + 1)
  end
end
V.tanh = tanh

---------------------------------------------------------------------------
-- §2: the description
---------------------------------------------------------------------------
local PREFIX = "truck.build: "

local function fail(where, fmt, ...)
  error(PREFIX .. (where and (where .. ": ") or "") .. string.format(fmt, ...), 0)
end

-- Levenshtein distance, for "did you mean"
local function distance(a, b)
  a, b = a:lower(), b:lower()
  local prev = {}
  for j = 0, #b do prev[j] = j end
  for i = 1, #a do
    local cur = { [0] = i }
    for j = 1, #b do
      local cost = a:sub(i, i) == b:sub(j, j) and 0 or 1
      cur[j] = math.min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost)
    end
    prev = cur
  end
  return prev[#b]
end

local function suggest(word, candidates)
  local best, bd = nil, huge
  for _, c in ipairs(candidates) do
    local d = distance(word, c)
    if d < bd then best, bd = c, d end
  end
  if best and bd <= math.max(2, #word // 3) then return " (did you mean '" .. best .. "'?)" end
  return ""
end

local TOP_FIELDS = { "name", "g", "vmu", "bodies", "links", "tyres" }
local BODY_FIELDS = { "name", "mass", "Iy", "Ix", "x" }
local LINK_FIELDS = { "name", "upper", "lower", "x", "y", "k", "c", "mu", "friction", "vmu", "kbs", "fd" }
local TYRE_FIELDS = { "name", "body", "x", "y", "k", "c", "footprint", "track", "axle" }
V.FIELDS = { top = TOP_FIELDS, body = BODY_FIELDS, link = LINK_FIELDS, tyre = TYRE_FIELDS }

local function set(list)
  local s = {}
  for _, k in ipairs(list) do s[k] = true end
  return s
end
local FIELDSET = { top = set(TOP_FIELDS), body = set(BODY_FIELDS), link = set(LINK_FIELDS),
                   tyre = set(TYRE_FIELDS) }

local function check_fields(where, t, kind)
  local names = {}
  for k in pairs(t) do names[#names + 1] = k end
  table.sort(names, function(a, b) return tostring(a) < tostring(b) end)
  for _, k in ipairs(names) do
    if type(k) ~= "string" or not FIELDSET[kind][k] then
      fail(where, "unknown field '%s'%s", tostring(k), suggest(tostring(k), V.FIELDS[kind]))
    end
  end
end

local function isfinite(v) return v == v and v ~= huge and v ~= -huge end

-- number field: rule ">0", ">=0" or nil (any finite); required or default
local function num(where, t, field, rule, required, default)
  local v = t[field]
  if v == nil then
    if required then fail(where, "%s is required", field) end
    return default
  end
  if type(v) ~= "number" then fail(where, "%s must be a number (got %s)", field, type(v)) end
  if not isfinite(v) then fail(where, "%s must be finite (got %s)", field, tostring(v)) end
  if rule == ">0" and not (v > 0) then fail(where, "%s must be > 0 (got %.17g)", field, v) end
  if rule == ">=0" and not (v >= 0) then fail(where, "%s must be >= 0 (got %.17g)", field, v) end
  return v
end

local function label(kind, i, name)
  if name ~= nil then return string.format("%s[%d] ('%s')", kind, i, tostring(name)) end
  return string.format("%s[%d]", kind, i)
end

local function array(where, v, field, need_one)
  if v == nil then
    if need_one then fail(where, "%s is required", field) end
    return {}
  end
  if type(v) ~= "table" then fail(where, "%s must be a table (got %s)", field, type(v)) end
  if need_one and #v < 1 then fail(where, "%s needs at least one entry", field) end
  for k in pairs(v) do
    if math.type(k) ~= "integer" or k < 1 or k > #v then
      fail(where, "%s must be a list (key %s)", field, tostring(k))
    end
  end
  return v
end

local function name_of(where, t, i)
  local v = t.name
  if v == nil then return tostring(i), false end
  if type(v) ~= "string" or v == "" then fail(where, "name must be a non-empty string") end
  return v, true
end

-- the unit-vector of a point (x, y) on body b: list of {dof, coefficient}
-- w_B(x, y) = z + (X_B − x)·θ + y·φ
local function point_jac(b, x, y)
  local J = { { b.dof.z, 1 } }
  if b.dof.theta then J[#J + 1] = { b.dof.theta, b.x - x } end
  if b.dof.phi then J[#J + 1] = { b.dof.phi, y } end
  return J
end

-- build(desc) → veh: every element resolved (defaults, body indices, DOF
-- numbers, tracks, axles), the point Jacobians, and the §4 statics
-- (veh.static); raises errors naming the element.
function V.build(desc)
  if type(desc) ~= "table" then fail(nil, "description must be a table (got %s)", type(desc)) end
  check_fields(nil, desc, "top")
  local veh = { bodies = {}, links = {}, tyres = {}, dofs = {} }
  if desc.name ~= nil and type(desc.name) ~= "string" then fail(nil, "name must be a string") end
  veh.name = desc.name
  veh.g = num(nil, desc, "g", ">0", false, 9.81)
  veh.vmu = num(nil, desc, "vmu", ">0", false, 0.01)
  local bodies = array(nil, desc.bodies, "bodies", true)
  local links = array(nil, desc.links, "links", false)
  local tyres = array(nil, desc.tyres, "tyres", true)

  -- bodies
  local byname, bnames = {}, {}
  for i, d in ipairs(bodies) do
    local where = label("bodies", i, type(d) == "table" and d.name or nil)
    if type(d) ~= "table" then fail(where, "must be a table (got %s)", type(d)) end
    check_fields(where, d, "body")
    if d.name == nil then fail(where, "name is required") end
    local name = name_of(where, d, i)
    if byname[name] then fail(where, "duplicate body name '%s' (also bodies[%d])", name, byname[name]) end
    local b = { name = name, index = i }
    b.mass = num(where, d, "mass", ">0", true)
    b.Iy = num(where, d, "Iy", ">0", false)
    b.Ix = num(where, d, "Ix", ">0", false)
    b.x = num(where, d, "x", nil, true)
    b.dof = {}
    for _, kind in ipairs { "z", "theta", "phi" } do
      local inertia
      if kind == "z" then inertia = b.mass elseif kind == "theta" then inertia = b.Iy else inertia = b.Ix end
      if inertia then
        local n = #veh.dofs + 1
        veh.dofs[n] = { body = i, kind = kind, name = name .. "." .. kind, inertia = inertia }
        b.dof[kind] = n
      end
    end
    byname[name] = i
    bnames[#bnames + 1] = name
    veh.bodies[i] = b
  end
  veh.ndof = #veh.dofs

  local function body_ref(where, d, field)
    local v = d[field]
    if v == nil then fail(where, "%s is required", field) end
    if type(v) ~= "string" then fail(where, "%s must be a body name (got %s)", field, type(v)) end
    local i = byname[v]
    if not i then
      local what = field == "body" and "body" or (field .. " body")
      fail(where, "%s '%s' not found%s", what, v, suggest(v, bnames))
    end
    return i
  end

  -- links
  local lnames = {}
  for i, d in ipairs(links) do
    local where = label("links", i, type(d) == "table" and d.name or nil)
    if type(d) ~= "table" then fail(where, "must be a table (got %s)", type(d)) end
    check_fields(where, d, "link")
    local name, explicit = name_of(where, d, i)
    local e = { name = name, explicit_name = explicit, index = i }
    e.upper = body_ref(where, d, "upper")
    e.lower = body_ref(where, d, "lower")
    if e.upper == e.lower then
      fail(where, "upper and lower are the same body '%s'", veh.bodies[e.upper].name)
    end
    e.x = num(where, d, "x", nil, true)
    e.y = num(where, d, "y", nil, true)
    e.k = num(where, d, "k", ">=0", false, 0)
    e.c = num(where, d, "c", ">=0", false, 0)
    if d.mu ~= nil and d.friction ~= nil then fail(where, "give mu or friction, not both") end
    e.mu = num(where, d, "mu", ">=0", false, 0)
    e.friction = num(where, d, "friction", ">=0", false)
    e.vmu = num(where, d, "vmu", ">0", false, veh.vmu)
    e.kbs = num(where, d, "kbs", ">=0", false, 0)
    e.fd = num(where, d, "fd", ">0", false)
    if e.kbs > 0 and e.fd == nil then fail(where, "fd is required when kbs > 0") end
    e.suspension = e.kbs > 0 or e.fd ~= nil
    if lnames[name] then fail(where, "duplicate link name '%s' (also links[%d])", name, lnames[name]) end
    lnames[name] = i
    -- Δ = w_L − w_U
    local J = {}
    for _, p in ipairs(point_jac(veh.bodies[e.lower], e.x, e.y)) do J[#J + 1] = { p[1], p[2] } end
    for _, p in ipairs(point_jac(veh.bodies[e.upper], e.x, e.y)) do J[#J + 1] = { p[1], -p[2] } end
    e.J = J
    veh.links[i] = e
  end

  -- tyres
  local tnames = {}
  local xmin, xmax = huge, -huge
  for i, d in ipairs(tyres) do
    local where = label("tyres", i, type(d) == "table" and d.name or nil)
    if type(d) ~= "table" then fail(where, "must be a table (got %s)", type(d)) end
    check_fields(where, d, "tyre")
    local name, explicit = name_of(where, d, i)
    local t = { name = name, explicit_name = explicit, index = i }
    t.body = body_ref(where, d, "body")
    t.x = num(where, d, "x", nil, true)
    t.y = num(where, d, "y", nil, true)
    t.k = num(where, d, "k", ">0", true)
    t.c = num(where, d, "c", ">=0", false, 0)
    t.footprint = num(where, d, "footprint", ">=0", false, 0)
    local tr = d.track
    if tr == nil then
      if t.y > 0 then tr = "left" elseif t.y < 0 then tr = "right"
      else fail(where, "track is required when y = 0") end
    elseif tr ~= "left" and tr ~= "right" then
      fail(where, "track must be \"left\" or \"right\" (got %s)", tostring(tr))
    end
    t.track = tr
    t.tracki = tr == "left" and 1 or 2
    if d.axle ~= nil then
      local a = d.axle
      if math.type(a) ~= "integer" and not (type(a) == "number" and a == floor(a)) then
        fail(where, "axle must be a whole number (got %s)", tostring(a))
      end
      if a < 1 then fail(where, "axle must be >= 1 (got %s)", tostring(a)) end
      t.explicit_axle = floor(a)
    end
    if tnames[name] then fail(where, "duplicate tyre name '%s' (also tyres[%d])", name, tnames[name]) end
    tnames[name] = i
    t.J = point_jac(veh.bodies[t.body], t.x, t.y)
    if t.x < xmin then xmin = t.x end
    if t.x > xmax then xmax = t.x end
    veh.tyres[i] = t
  end
  veh.x0, veh.xlast = xmin, xmax

  -- axle numbers: walk the tyres front to back (by x, ties in description
  -- order); a tyre within 1 mm (≤ 1e-3 m) of the front-most tyre of the
  -- current axle joins it, else starts the next.  Every tyre takes part in the
  -- walk; an explicit `axle` then replaces that tyre's number only.
  local order = {}
  for i = 1, #veh.tyres do order[i] = i end
  table.sort(order, function(a, b)
    local ta, tb = veh.tyres[a], veh.tyres[b]
    if ta.x ~= tb.x then return ta.x < tb.x end
    return a < b
  end)
  local axle, front = 0, nil
  for _, i in ipairs(order) do
    local t = veh.tyres[i]
    if front == nil or t.x - front > 1e-3 then
      axle = axle + 1
      front = t.x
    end
    t.default_axle = axle
    t.axle = t.explicit_axle or axle
  end
  local naxles = 0
  for _, t in ipairs(veh.tyres) do if t.axle > naxles then naxles = t.axle end end
  veh.axles = {}
  for a = 1, naxles do veh.axles[a] = {} end
  for i, t in ipairs(veh.tyres) do table.insert(veh.axles[t.axle], i) end
  for a = 1, naxles do
    if #veh.axles[a] == 0 then fail(nil, "axle %d has no tyre (axle numbers must be 1..%d)", a, naxles) end
  end

  veh.static = V.static(veh)
  return veh
end

---------------------------------------------------------------------------
-- dense linear algebra (own): Gaussian elimination with partial pivoting,
-- cyclic Jacobi eigenvalues
---------------------------------------------------------------------------
local function copy_matrix(A)
  local B = {}
  for i = 1, #A do
    B[i] = {}
    for j = 1, #A[i] do B[i][j] = A[i][j] end
  end
  return B
end

-- solve A x = b (A n×n, not modified); one step of iterative refinement
local function solve(A, b)
  local n = #A
  local function gauss(rhs)
    local M = copy_matrix(A)
    local x = {}
    for i = 1, n do x[i] = rhs[i] end
    for k = 1, n do
      local p, pv = k, abs(M[k][k])
      for i = k + 1, n do
        if abs(M[i][k]) > pv then p, pv = i, abs(M[i][k]) end
      end
      assert(pv > 0, "singular matrix")
      M[k], M[p] = M[p], M[k]
      x[k], x[p] = x[p], x[k]
      for i = k + 1, n do
        local f = M[i][k] / M[k][k]
        if f ~= 0 then
          for j = k, n do M[i][j] = M[i][j] - f * M[k][j] end
          x[i] = x[i] - f * x[k]
        end
      end
    end
    for i = n, 1, -1 do
      local s = x[i]
      for j = i + 1, n do s = s - M[i][j] * x[j] end
      x[i] = s / M[i][i]
    end
    return x
  end
  local x = gauss(b)
  for _ = 1, 2 do
    local r = {}
    for i = 1, n do
      local s = b[i]
      for j = 1, n do s = s - A[i][j] * x[j] end
      r[i] = s
    end
    local dx = gauss(r)
    for i = 1, n do x[i] = x[i] + dx[i] end
  end
  return x
end
V.solve = solve

-- eigenvalues of a symmetric matrix (cyclic Jacobi), ascending
local function eigenvalues(A0)
  local A = copy_matrix(A0)
  local n = #A
  for _ = 1, 100 do
    local off = 0
    for i = 1, n do for j = i + 1, n do off = off + A[i][j] ^ 2 end end
    if off < 1e-30 then break end
    for p = 1, n - 1 do
      for q = p + 1, n do
        if A[p][q] ~= 0 then
          local theta = (A[q][q] - A[p][p]) / (2 * A[p][q])
          local t = (theta >= 0 and 1 or -1) / (abs(theta) + sqrt(theta * theta + 1))
          local c = 1 / sqrt(t * t + 1)
          local s = t * c
          for k = 1, n do
            local akp, akq = A[k][p], A[k][q]
            A[k][p] = c * akp - s * akq
            A[k][q] = s * akp + c * akq
          end
          for k = 1, n do
            local apk, aqk = A[p][k], A[q][k]
            A[p][k] = c * apk - s * aqk
            A[q][k] = s * apk + c * aqk
          end
        end
      end
    end
  end
  local ev = {}
  for i = 1, n do ev[i] = A[i][i] end
  table.sort(ev)
  return ev
end
V.eigenvalues = eigenvalues

---------------------------------------------------------------------------
-- §4: statics
---------------------------------------------------------------------------
local DOF_WORD = { z = "bounce", theta = "pitch", phi = "roll" }

-- K and f of the linear vehicle on a flat road (tyres as springs to ground)
function V.stiffness(veh)
  local n = veh.ndof
  local K, f = {}, {}
  for i = 1, n do
    K[i] = {}
    for j = 1, n do K[i][j] = 0 end
    f[i] = 0
  end
  local function add(J, k)
    for _, a in ipairs(J) do
      for _, b in ipairs(J) do
        K[a[1]][b[1]] = K[a[1]][b[1]] + k * a[2] * b[2]
      end
    end
  end
  for _, e in ipairs(veh.links) do add(e.J, e.k) end
  for _, t in ipairs(veh.tyres) do add(t.J, t.k) end
  for _, b in ipairs(veh.bodies) do f[b.dof.z] = -b.mass * veh.g end
  return K, f
end

local function dot(J, q)
  local s = 0
  for _, p in ipairs(J) do s = s + p[2] * q[p[1]] end
  return s
end
V.dot = dot

-- static(veh) → { u, links = {[e] = {name, force}}, tyres = {[i] = {name, axle, force}},
-- wheels = {F_S per tyre}, axles = {sum per axle}, total }
function V.static(veh)
  if veh.static then return veh.static end
  local K, f = V.stiffness(veh)
  local n = veh.ndof
  -- mechanism check: K scaled to unit diagonal; the first leading block whose
  -- smallest eigenvalue is below 1e-10 names its last DOF
  local d = {}
  for i = 1, n do d[i] = K[i][i] end
  for m = 1, n do
    local singular = not (d[m] > 0)
    if not singular then
      local B = {}
      for i = 1, m do
        B[i] = {}
        for j = 1, m do B[i][j] = K[i][j] / sqrt(d[i] * d[j]) end
      end
      singular = eigenvalues(B)[1] < 1e-10
    end
    if singular then
      local dof = veh.dofs[m]
      fail(nil, "body '%s' %s is not held", veh.bodies[dof.body].name, DOF_WORD[dof.kind])
    end
  end
  local u = solve(K, f)
  local st = { u = u, K = K, f = f, links = {}, tyres = {}, wheels = {}, axles = {}, total = 0 }
  for i, e in ipairs(veh.links) do
    e.S = e.k * dot(e.J, u)
    st.links[i] = { name = e.name, force = e.S }
  end
  for i, t in ipairs(veh.tyres) do
    t.FS = -t.k * dot(t.J, u)
    st.tyres[i] = { name = t.name, axle = t.axle, force = t.FS }
    st.wheels[i] = t.FS
    st.total = st.total + t.FS
  end
  for a, list in ipairs(veh.axles) do
    local s = 0
    for _, i in ipairs(list) do s = s + veh.tyres[i].FS end
    st.axles[a] = s
  end
  for i, t in ipairs(veh.tyres) do
    if not (t.FS > 0) then
      fail(label("tyres", i, t.explicit_name and t.name or nil), "static load %.6g N is not positive", t.FS)
    end
  end
  for i, e in ipairs(veh.links) do
    if e.mu > 0 and not (e.S > 0) then
      fail(label("links", i, e.explicit_name and e.name or nil),
        "static force %.6g N is not positive (needed by mu > 0)", e.S)
    end
  end
  return st
end

-- the resolved description: numbers only, every tyre with track and axle
function V.describe(veh)
  local d = { name = veh.name, g = veh.g, vmu = veh.vmu, bodies = {}, links = {}, tyres = {} }
  for i, b in ipairs(veh.bodies) do
    d.bodies[i] = { name = b.name, mass = b.mass, Iy = b.Iy, Ix = b.Ix, x = b.x }
  end
  for i, e in ipairs(veh.links) do
    d.links[i] = { name = e.name, upper = veh.bodies[e.upper].name, lower = veh.bodies[e.lower].name,
                   x = e.x, y = e.y, k = e.k, c = e.c, vmu = e.vmu, kbs = e.kbs, fd = e.fd }
    if e.friction then d.links[i].friction = e.friction else d.links[i].mu = e.mu end
  end
  for i, t in ipairs(veh.tyres) do
    d.tyres[i] = { name = t.name, body = veh.bodies[t.body].name, x = t.x, y = t.y, k = t.k, c = t.c,
                   footprint = t.footprint, track = t.track, axle = t.axle }
  end
  return d
end

---------------------------------------------------------------------------
-- road: natural cubic spline per track (own), exact integral for footprints
---------------------------------------------------------------------------
-- second derivatives of the natural spline through h on a uniform grid dx:
-- m[i-1] + 4 m[i] + m[i+1] = 6 (h[i+1] − 2h[i] + h[i-1]) / dx², m[1] = m[n] = 0
local function natural_spline(h, dx)
  local n = #h
  local m = {}
  for i = 1, n do m[i] = 0 end
  if n < 3 then return m end
  -- tridiagonal rows i = 2..n-1: sub 1, diag 4, super 1
  local c, r = {}, {}
  for i = 2, n - 1 do
    local rhs = 6 * (h[i + 1] - 2 * h[i] + h[i - 1]) / (dx * dx)
    if i == 2 then
      c[i] = 1 / 4
      r[i] = rhs / 4
    else
      local den = 4 - c[i - 1]
      c[i] = 1 / den
      r[i] = (rhs - r[i - 1]) / den
    end
  end
  m[n - 1] = r[n - 1]
  for i = n - 2, 2, -1 do m[i] = r[i] - c[i] * m[i + 1] end
  return m
end

-- V.road{ dx =, left =, right = } or { x = {uniform}, left =, right = }; right
-- defaults to left.  Each track is shifted so its first sample is 0.
-- r:eval(track, x) → h, slope (track 1 = left, 2 = right; or "left"/"right");
-- r:integral(track, x) → ∫_0^x h; r:mean(track, X, L) → mean over [X−L/2, X+L/2]
-- and d(mean)/dX.
function V.road(spec)
  local dx = spec.dx
  if not dx then
    local x = assert(spec.x, "V.road: dx or x needed")
    dx = (x[#x] - x[1]) / (#x - 1)
  end
  local tracks = {}
  for s, src in ipairs { spec.left, spec.right or spec.left } do
    local h = {}
    for i = 1, #src do h[i] = src[i] - src[1] end
    local m = natural_spline(h, dx)
    -- cumulative integral at the knots: ∫ over [x_i, x_{i+1}] = dx(a+b)/2 − dx³(ma+mb)/24
    local I = { [1] = 0 }
    for i = 1, #h - 1 do
      I[i + 1] = I[i] + dx * (h[i] + h[i + 1]) / 2 - dx ^ 3 * (m[i] + m[i + 1]) / 24
    end
    tracks[s] = { h = h, m = m, I = I }
  end
  local n = #tracks[1].h
  assert(#tracks[2].h == n, "V.road: tracks differ in length")
  local xend = (n - 1) * dx
  local r = { dx = dx, n = n, length = xend, tracks = tracks }
  local function interval(x)
    local i = floor(x / dx)
    if i > n - 2 then i = n - 2 end
    if i < 0 then i = 0 end
    return i
  end
  local function tidx(track)
    if track == "left" then return 1 elseif track == "right" then return 2 end
    return track
  end
  function r.eval(_, track, x)
    local tr = tracks[tidx(track)]
    if x <= 0 then return 0, 0 end
    if x >= xend then return tr.h[n], 0 end
    local i = interval(x)
    local a, b, ma, mb = tr.h[i + 1], tr.h[i + 2], tr.m[i + 1], tr.m[i + 2]
    local u = (x - i * dx) / dx
    local w = 1 - u
    local val = w * a + u * b + dx * dx / 6 * ((w ^ 3 - w) * ma + (u ^ 3 - u) * mb)
    local slope = (b - a) / dx + dx / 6 * ((3 * u * u - 1) * mb - (3 * w * w - 1) * ma)
    return val, slope
  end
  function r.integral(_, track, x)
    local tr = tracks[tidx(track)]
    if x <= 0 then return 0 end
    if x >= xend then return tr.I[n] + tr.h[n] * (x - xend) end
    local i = interval(x)
    local a, b, ma, mb = tr.h[i + 1], tr.h[i + 2], tr.m[i + 1], tr.m[i + 2]
    local u = (x - i * dx) / dx
    local w = 1 - u
    -- ∫_0^u [w a + u b + dx²/6((w³−w) ma + (u³−u) mb)] du · dx
    local part = a * (u - u * u / 2) + b * u * u / 2
      + dx * dx / 6 * (ma * (-(w ^ 4) / 4 + w * w / 2 - 1 / 4) + mb * (u ^ 4 / 4 - u * u / 2))
    return tr.I[i + 1] + dx * part
  end
  function r.mean(self, track, X, L)
    local lo, hi = X - L / 2, X + L / 2
    local mean = (self:integral(track, hi) - self:integral(track, lo)) / L
    local hh = self:eval(track, hi)
    local hl = self:eval(track, lo)
    return mean, (hh - hl) / L
  end
  return r
end

---------------------------------------------------------------------------
-- §3, §5: forces and the right-hand side
---------------------------------------------------------------------------
-- instance(veh, road, v): inst.rhs(t, y, dy) with y = [q(1..n), q̇(1..n)];
-- after a call inst.FT[i] (tyre forces), inst.D[e], inst.Dd[e], inst.F[e]
-- (link compressions, rates, forces) hold the values at (t, y).
function V.instance(veh, road, v)
  local st = V.static(veh)
  local n = veh.ndof
  local inertia = {}
  for i, d in ipairs(veh.dofs) do inertia[i] = d.inertia end
  -- flatten the Jacobians
  local L = {}
  for i, e in ipairs(veh.links) do
    local idx, cf = {}, {}
    for j, p in ipairs(e.J) do idx[j], cf[j] = p[1], p[2] end
    L[i] = { idx = idx, cf = cf, nj = #idx, k = e.k, c = e.c, vmu = e.vmu, kbs = e.kbs,
             fd = e.fd or huge, Ff = e.friction or e.mu * e.S }
  end
  local T = {}
  for i, t in ipairs(veh.tyres) do
    local idx, cf = {}, {}
    for j, p in ipairs(t.J) do idx[j], cf[j] = p[1], p[2] end
    T[i] = { idx = idx, cf = cf, nj = #idx, k = t.k, c = t.c, FS = t.FS, dS = t.FS / t.k,
             offset = t.x - veh.x0, track = t.tracki, L = t.footprint }
  end
  local FT, D, Dd, F = {}, {}, {}, {}
  local Q = {}
  local inst = { veh = veh, static = st, road = road, v = v, FT = FT, D = D, Dd = Dd, F = F }
  function inst.rhs(t, y, dy)
    for i = 1, n do Q[i] = 0 end
    for e = 1, #L do
      local l = L[e]
      local idx, cf = l.idx, l.cf
      local d, dd = 0, 0
      for j = 1, l.nj do
        d = d + cf[j] * y[idx[j]]
        dd = dd + cf[j] * y[n + idx[j]]
      end
      local f = l.k * d + l.c * dd
      if l.Ff ~= 0 then f = f + l.Ff * tanh(dd / l.vmu) end
      if d > l.fd then f = f + l.kbs * (d - l.fd) end
      D[e], Dd[e], F[e] = d, dd, f
      -- up on U, down on L: generalised force −f·J (J = J_L − J_U)
      for j = 1, l.nj do Q[idx[j]] = Q[idx[j]] - f * cf[j] end
    end
    for i = 1, #T do
      local tt = T[i]
      local idx, cf = tt.idx, tt.cf
      local xi, xid = 0, 0
      for j = 1, tt.nj do
        xi = xi + cf[j] * y[idx[j]]
        xid = xid + cf[j] * y[n + idx[j]]
      end
      local X = v * t - tt.offset
      local r, rd
      if tt.L > 0 then
        local mean, dmean = road:mean(tt.track, X, tt.L)
        r, rd = mean, v * dmean
      else
        local h, s = road:eval(tt.track, X)
        r, rd = h, v * s
      end
      local del = tt.dS + (r - xi)
      local f = 0
      if del > 0 then
        f = tt.k * del + tt.c * (rd - xid)
        if f < 0 then f = 0 end
      end
      FT[i] = f
      local df = f - tt.FS
      for j = 1, tt.nj do Q[idx[j]] = Q[idx[j]] + df * cf[j] end
    end
    for i = 1, n do
      dy[i] = y[n + i]
      dy[n + i] = Q[i] / inertia[i]
    end
    return dy
  end
  return inst
end

---------------------------------------------------------------------------
-- §6 (MODEL.md §8): statistics
---------------------------------------------------------------------------
-- nearest-rank percentile: the ceil(q·N)-th smallest
local function percentile(sorted, q)
  local n = #sorted
  local k = math.ceil(q * n - 1e-9)
  if k < 1 then k = 1 elseif k > n then k = n end
  return sorted[k]
end

function V.factors(F, FS)
  local n = #F
  local s2, lo, hi, zeros = 0, huge, -huge, 0
  local ratio = {}
  for i = 1, n do
    local f = F[i]
    s2 = s2 + (f - FS) * (f - FS)
    if f < lo then lo = f end
    if f > hi then hi = f end
    if f == 0 then zeros = zeros + 1 end
    ratio[i] = f / FS
  end
  table.sort(ratio)
  local dlc = sqrt(s2 / n) / FS
  return { Fs = FS, dlc = dlc, kdmin = lo / FS, kdmax = 1 + 1.64 * dlc, kdmax_peak = hi / FS,
           nu = 1 + 6 * dlc * dlc + 3 * dlc ^ 4, kd_p05 = percentile(ratio, 0.05),
           kd_p95 = percentile(ratio, 0.95), liftoff = zeros / n, n = n }
end

local RESULT = {}
RESULT.__index = RESULT
function RESULT.series(self, col)
  local s = self.record and self.record[col]
  if not s then error("no series '" .. tostring(col) .. "'", 2) end
  return s
end
function RESULT.columns(self) return self.record_columns end

-- simulate(veh | desc, road, opts): classic RK4, fixed dt; samples at
-- t = k·out_dt with warmup ≤ t ≤ duration (duration: total time from 0).
-- opts: speed (km/h, required), dt (1e-3), out_dt (1e-3, a multiple of dt),
-- warmup (default (x_last − x0)/v + 2), duration (default road length / v) or
-- distance (m, duration = distance / v), record, y0, observe(t, y, inst),
-- method ("rk4" only).
function V.simulate(veh, road, o)
  if not veh.ndof then veh = V.build(veh) end
  o = o or {}
  assert(o.method == nil or o.method == "rk4", "V.simulate: only rk4")
  local v = assert(o.speed, "V.simulate: speed needed") / 3.6
  local dt = o.dt or 1e-3
  local out_dt = o.out_dt or 1e-3
  local every = floor(out_dt / dt + 0.5)
  assert(every >= 1 and abs(every * dt - out_dt) < 1e-9 * out_dt, "V.simulate: out_dt must be a multiple of dt")
  local inst = V.instance(veh, road, v)
  local warmup = o.warmup or ((veh.xlast - veh.x0) / v + 2)
  local tend = o.duration or (o.distance and o.distance / v) or (road.length / v)
  local nsteps = floor(tend / dt + 1e-9)
  local n = veh.ndof
  local N = 2 * n
  local y, k1, k2, k3, k4, yt = {}, {}, {}, {}, {}, {}
  for i = 1, N do y[i] = (o.y0 and o.y0[i]) or 0 end
  local rhs = inst.rhs
  local ntyre, nlink = #veh.tyres, #veh.links
  local susp = {}
  for e, l in ipairs(veh.links) do if l.suspension then susp[#susp + 1] = e end end
  local Fw, nbs, maxD = {}, {}, {}
  for i = 1, ntyre do Fw[i] = {} end
  for j = 1, #susp do nbs[j], maxD[j] = 0, -huge end
  local rec, cols
  if o.record then
    cols = { "t" }
    for _, t in ipairs(veh.tyres) do cols[#cols + 1] = "F" .. t.name end
    for _, e in ipairs(susp) do cols[#cols + 1] = "D" .. veh.links[e].name end
    for _, d in ipairs(veh.dofs) do cols[#cols + 1] = d.name end
    rec = {}
    for _, c in ipairs(cols) do rec[c] = {} end
  end
  local ns = 0
  local function sample(t)
    rhs(t, y, k1)
    ns = ns + 1
    for i = 1, ntyre do Fw[i][ns] = inst.FT[i] end
    for j, e in ipairs(susp) do
      local d = inst.D[e]
      if d > (veh.links[e].fd or huge) then nbs[j] = nbs[j] + 1 end
      if d > maxD[j] then maxD[j] = d end
    end
    if rec then
      local c = 1
      rec.t[ns] = t
      for i = 1, ntyre do c = c + 1; rec[cols[c]][ns] = inst.FT[i] end
      for _, e in ipairs(susp) do c = c + 1; rec[cols[c]][ns] = inst.D[e] end
      for i = 1, n do c = c + 1; rec[cols[c]][ns] = y[i] end
    end
  end
  local h = dt
  for step = 0, nsteps do
    local t = step * dt
    if step % every == 0 and t >= warmup then sample(t) end
    if o.observe then o.observe(t, y, inst) end
    if step == nsteps then break end
    rhs(t, y, k1)
    for i = 1, N do yt[i] = y[i] + 0.5 * h * k1[i] end
    rhs(t + 0.5 * h, yt, k2)
    for i = 1, N do yt[i] = y[i] + 0.5 * h * k2[i] end
    rhs(t + 0.5 * h, yt, k3)
    for i = 1, N do yt[i] = y[i] + h * k3[i] end
    rhs(t + h, yt, k4)
    for i = 1, N do y[i] = y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) end
  end
  assert(ns > 0, "V.simulate: no samples after the warm-up")
  local st = inst.static
  local res = setmetatable({ wheels = {}, axles = {}, suspension = {}, y = y, nsamples = ns,
                             warmup = warmup, duration = tend, speed = o.speed, static = st,
                             record = rec, record_columns = cols, nlinks = nlink }, RESULT)
  for i, t in ipairs(veh.tyres) do
    local f = V.factors(Fw[i], t.FS)
    f.name, f.axle, f.side = t.name, t.axle, t.tracki == 1 and "L" or "R"
    res.wheels[i] = f
  end
  for a, list in ipairs(veh.axles) do
    local Fa, FS = {}, 0
    for _, i in ipairs(list) do FS = FS + veh.tyres[i].FS end
    for s = 1, ns do
      local sum = 0
      for _, i in ipairs(list) do sum = sum + Fw[i][s] end
      Fa[s] = sum
    end
    local f = V.factors(Fa, FS)
    f.name, f.axle = tostring(a), a
    res.axles[a] = f
  end
  for j, e in ipairs(susp) do
    local l = veh.links[e]
    res.suspension[j] = { name = l.name, fd = l.fd, bumpstop = nbs[j] / ns, max_compression = maxD[j] }
  end
  return res
end

---------------------------------------------------------------------------
-- §7: the paper's truck as a description (p: a MODEL.md §3 parameter table,
-- e.g. tests/ref/model.lua's params())
---------------------------------------------------------------------------
function V.paper(p)
  local Xt = p.l1                         -- tractor CG
  local Xs = p.l1 + p.l10 + p.l9          -- semitrailer CG
  local X2 = p.l1 + p.l2                  -- drive bogie pivot
  local X3 = Xs + p.l6                    -- trailer bogie pivot
  local Xk = p.l1 + p.l10                 -- fifth wheel
  local d = {
    name = "quynh2011", g = p.g, vmu = p.vmu,
    bodies = {
      { name = "tractor", mass = p.M1, Iy = p.Icy, Ix = p.Icx, x = Xt },
      { name = "trailer", mass = p.M2, Iy = p.Isy, Ix = p.Isx, x = Xs },
      { name = "axle1", mass = p.mA1, Ix = p.I1x, x = 0 },
      { name = "bogie2", mass = p.mA2, Iy = p.I2y, Ix = p.I2x, x = X2 },
      { name = "bogie3", mass = p.mA3, Iy = p.I3y, Ix = p.I3x, x = X3 },
    },
    links = {}, tyres = {},
  }
  local sides = { { "L", 1 }, { "R", -1 } }
  local groups = {
    { "1", "tractor", "axle1", 0, p.b1, p.K1, p.C1, p.mu1, p.fd1, p.Kbs1 },
    { "2", "tractor", "bogie2", X2, p.b2, p.K2, p.C2, p.mu2, p.fd2, p.Kbs2 },
    { "3", "trailer", "bogie3", X3, p.b3, p.K3, p.C3, p.mu3, p.fd3, p.Kbs3 },
  }
  for _, g in ipairs(groups) do
    for _, s in ipairs(sides) do
      d.links[#d.links + 1] = { name = g[1] .. s[1], upper = g[2], lower = g[3], x = g[4], y = s[2] * g[5],
                                k = g[6], c = g[7], mu = g[8], fd = g[9], kbs = g[10] }
    end
  end
  for _, s in ipairs(sides) do
    d.links[#d.links + 1] = { name = "k" .. s[1], upper = "trailer", lower = "tractor", x = Xk,
                              y = s[2] * p.bk, k = p.Kk, c = p.Ck }
  end
  local wheels = {
    { "1", "axle1", 0, p.b1, p.KT1, p.CT1 },
    { "2", "bogie2", X2 - p.l3, p.b2, p.KT2, p.CT2 },
    { "3", "bogie2", X2 + p.l4, p.b2, p.KT3, p.CT3 },
    { "4", "bogie3", X3 - p.l7, p.b3, p.KT4, p.CT4 },
    { "5", "bogie3", X3 + p.l8, p.b3, p.KT5, p.CT5 },
  }
  for _, w in ipairs(wheels) do
    for _, s in ipairs(sides) do
      d.tyres[#d.tyres + 1] = { name = w[1] .. s[1], body = w[2], x = w[3], y = s[2] * w[4], k = w[5], c = w[6] }
    end
  end
  return d
end

return V
