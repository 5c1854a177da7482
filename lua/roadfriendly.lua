-- roadfriendly.lua — the road-friendly suspension test of Council Directive
-- 96/53/EC, Annex II, run on a model (t:roadfriendly, plot.roadfriendly):
-- the free, transient, low-frequency bounce of the sprung mass over the
-- tested axle group, seen in the relative displacement between the axles and
-- the chassis right above them, after a drop off an 80 mm step at 5 km/h, a
-- pull-down to 1.5 x the static axle load, or a lift of 80 mm; its frequency
-- (<= 2.0 Hz), its damping with the dampers working (> 20 % of critical) and
-- without them (<= 50 % of that).  vrsh-model(7), ROAD-FRIENDLY TEST, says
-- how each number is made.
local M = {}
local fmt = string.format

local STEP, LIFT, PULL = 0.08, 0.08, 1.5        -- the annex's 80 mm and 1.5 x
local LIMIT_F, LIMIT_D, LIMIT_RATIO = 2.0, 0.20, 0.5
local GROUP_GAP = 2.0                            -- m: axles closer than this form a group

local function err(msg, ...) error(fmt("truck:roadfriendly: " .. msg, ...), 0) end

-- the DOFs of a description: index by (body, kind) and the row of a point
local function dofs(d)
  local idx, n = {}, 0
  for _, b in ipairs(d.bodies) do
    local e = { body = b }
    n = n + 1; e.z = n
    if b.Iy then n = n + 1; e.th = n end
    if b.Ix then n = n + 1; e.ph = n end
    idx[b.name] = e
  end
  local function row(bname, x, y, s, r)
    local e = idx[bname]
    r[e.z] = (r[e.z] or 0) + s
    if e.th then r[e.th] = (r[e.th] or 0) + s * (e.body.x - x) end
    if e.ph then r[e.ph] = (r[e.ph] or 0) + s * y end
    return r
  end
  return idx, n, row
end

-- the DOF names in order, as the record's columns
local function dof_names(d)
  local names = {}
  for _, b in ipairs(d.bodies) do
    names[#names + 1] = b.name .. ".z"
    if b.Iy then names[#names + 1] = b.name .. ".theta" end
    if b.Ix then names[#names + 1] = b.name .. ".phi" end
  end
  return names
end

-- K u = f by Gaussian elimination with partial pivoting (n is small)
local function solve(K, f, n)
  local A, b = {}, {}
  for i = 1, n do A[i] = {}; for j = 1, n do A[i][j] = K[i][j] end; b[i] = f[i] end
  for c = 1, n do
    local p, big = c, math.abs(A[c][c])
    for r = c + 1, n do if math.abs(A[r][c]) > big then p, big = r, math.abs(A[r][c]) end end
    if big == 0 then return nil end
    A[c], A[p] = A[p], A[c]; b[c], b[p] = b[p], b[c]
    for r = c + 1, n do
      local m = A[r][c] / A[c][c]
      if m ~= 0 then
        for j = c, n do A[r][j] = A[r][j] - m * A[c][j] end
        b[r] = b[r] - m * b[c]
      end
    end
  end
  local u = {}
  for c = n, 1, -1 do
    local s = b[c]
    for j = c + 1, n do s = s - A[c][j] * u[j] end
    u[c] = s / A[c][c]
  end
  return u
end

-- the linear stiffness matrix of links and tyres (vrsh-model(7), STATIC EQUILIBRIUM)
local function stiffness(d, n, row)
  local K = {}
  for i = 1, n do K[i] = {}; for j = 1, n do K[i][j] = 0 end end
  local function add(r, k)
    for i, a in pairs(r) do for j, b in pairs(r) do K[i][j] = K[i][j] + k * a * b end end
  end
  for _, l in ipairs(d.links or {}) do add(row(l.upper, l.x, l.y, -1, row(l.lower, l.x, l.y, 1, {})), l.k or 0) end
  for _, t in ipairs(d.tyres) do add(row(t.body, t.x, t.y, 1, {}), t.k) end
  return K
end

local function dot(r, u) local s = 0; for i, a in pairs(r) do s = s + a * u[i] end; return s end

-- the tested group: its axle numbers, tyres, links, chassis and place
local function find_group(t, d, o)
  local st = t:static()
  local axles = {}
  for i, y in ipairs(d.tyres) do
    local a = axles[y.axle] or { n = y.axle, x = 0, m = 0, load = 0, tyres = {} }
    a.x, a.m, a.load = a.x + y.x, a.m + 1, a.load + st.tyres[i].force
    a.tyres[#a.tyres + 1] = i
    axles[y.axle] = a
  end
  for _, a in pairs(axles) do a.x = a.x / a.m end
  local group
  if o.group ~= nil then
    local g = type(o.group) == "number" and { o.group } or o.group
    if type(g) ~= "table" or #g == 0 then err("option 'group' must be an axle number or a list of them") end
    group = {}
    for _, a in ipairs(g) do
      if not axles[a] then err("option 'group': the vehicle has no axle %s (axles 1 .. %d)", tostring(a), #axles) end
      group[#group + 1] = a
    end
  else
    -- groups: consecutive axles closer than GROUP_GAP; the heaviest behind the front axle
    local groups, cur = {}, nil
    for a = 1, #axles do
      if cur and axles[a].x - axles[a - 1].x < GROUP_GAP then cur[#cur + 1] = a
      else cur = { a }; groups[#groups + 1] = cur end
    end
    local best, bl = nil, -1
    for gi, g in ipairs(groups) do
      local load = 0
      for _, a in ipairs(g) do load = load + axles[a].load end
      if (gi > 1 or #groups == 1) and load > bl then best, bl = g, load end
    end
    group = best
  end
  table.sort(group)
  -- the bodies carrying the group's tyres, the links that hold them, and the chassis above
  local ingroup, bodies, tyres, load, x = {}, {}, {}, 0, 0
  for _, a in ipairs(group) do ingroup[a] = true end
  for i, y in ipairs(d.tyres) do
    if ingroup[y.axle] then
      tyres[#tyres + 1] = i
      bodies[y.body] = true
      load = load + st.tyres[i].force
      x = x + y.x
    end
  end
  x = x / #tyres
  local links, chassis = {}, nil
  for i, l in ipairs(d.links or {}) do
    if bodies[l.lower] and not bodies[l.upper] then
      links[#links + 1] = i
      chassis = chassis or l.upper
    end
  end
  if #links == 0 then
    err("no suspension link holds the group's axles from a body above them (axles %s)", table.concat(group, ", "))
  end
  return { axles = group, tyres = tyres, links = links, chassis = chassis, load = load, x = x, bodies = bodies }
end

-- the mean compression of the group's links from a record (the relative
-- displacement between the axles and the chassis above them)
local function relative(d, res, grp)
  local _, _, row = dofs(d)
  local names = dof_names(d)
  local cols = {}
  for i, nm in ipairs(names) do cols[i] = res:series(nm) end
  local rows = {}
  for k, li in ipairs(grp.links) do
    local l = d.links[li]
    rows[k] = row(l.upper, l.x, l.y, -1, row(l.lower, l.x, l.y, 1, {}))
  end
  local out, q = {}, {}
  for s = 1, #cols[1] do
    for i = 1, #names do q[i] = cols[i][s] end
    local sum = 0
    for _, r in ipairs(rows) do sum = sum + dot(r, q) end
    out[s] = sum / #rows
  end
  return out
end

-- the peaks (local extrema) of x(t) from index i0, larger than a share of
-- the first one (the rest is noise or friction's dead band)
local function peaks(ts, x, i0)
  local p = {}
  for i = math.max(i0, 2), #x - 1 do
    if (x[i] > x[i - 1] and x[i] >= x[i + 1]) or (x[i] < x[i - 1] and x[i] <= x[i + 1]) then
      p[#p + 1] = { t = ts[i], a = x[i], i = i }
    end
  end
  local keep, first = {}, nil
  for _, e in ipairs(p) do
    first = first or math.abs(e.a)
    if math.abs(e.a) >= 0.01 * first then
      -- alternate signs only: a wiggle inside a half cycle is not a peak
      local last = keep[#keep]
      if last and (last.a > 0) == (e.a > 0) then
        if math.abs(e.a) > math.abs(last.a) then keep[#keep] = e end
      else
        keep[#keep + 1] = e
      end
    end
  end
  return keep
end

-- damping from successive peaks of the same sign
local function damping_of(A1, A2)
  if not (A1 > 0 and A2 > 0) then return nil end
  local delta = math.log(A1 / A2)
  return delta / math.sqrt(4 * math.pi ^ 2 + delta ^ 2), delta / (2 * math.pi), delta
end

-- one transient: the run, the relative displacement after t0, its peaks,
-- frequency and damping
local function transient(t, d, grp, method, o)
  local sim = { speed = 5, out_dt = 2e-3, record = true }
  local r, t0, pull_force
  local span = d.tyres[1].x
  for _, y in ipairs(d.tyres) do span = math.max(span, y.x) end
  local x0 = math.huge
  for _, y in ipairs(d.tyres) do x0 = math.min(x0, y.x) end
  span = span - x0
  if method == "step" then
    -- a plateau 80 mm high under the whole vehicle, then the step down, then
    -- flat; the tyres see it through their footprint
    local L = o.footprint
    local dd = t:describe()
    for _, y in ipairs(dd.tyres) do y.footprint = L end
    t = truck.build(dd)
    local xs, dx = 2.0, 0.005
    local len = xs + span + 5 * 1.389 + 10
    local xx, h = {}, {}
    for i = 0, math.floor(len / dx) do
      xx[#xx + 1] = i * dx
      h[#h + 1] = i * dx < xs and 0 or -STEP
    end
    r = road.profile { x = xx, h = h }
    -- the group's rear-most tyre off the step (its footprint too)
    local last = -math.huge
    for _, i in ipairs(grp.tyres) do last = math.max(last, d.tyres[i].x - x0) end
    t0 = (xs + last + L / 2) / (5 / 3.6)
    sim.duration = t0 + 6
    sim.warmup = 0
    sim.distance = nil
  else
    local idx, n, row = dofs(d)
    local K = stiffness(d, n, row)
    local f = {}
    for i = 1, n do f[i] = 0 end
    local pr = row(grp.chassis, grp.x, 0, 1, {})
    for i, a in pairs(pr) do f[i] = a end                  -- a unit force up on the chassis over the group
    local u = solve(K, f, n)
    if not u then err("the vehicle's stiffness matrix is singular") end
    local scale
    if method == "drop" then
      scale = LIFT / dot(pr, u)                            -- the chassis point 80 mm up
    else
      -- pulled down until the group's tyres carry 1.5 x their static load
      local dF = 0
      for _, i in ipairs(grp.tyres) do
        local y = d.tyres[i]
        dF = dF - y.k * dot(row(y.body, y.x, y.y, 1, {}), u)   -- load change per unit up-force
      end
      if not (dF < 0) then err("a force on the chassis over the group does not load its tyres") end
      scale = (PULL - 1) * grp.load / dF                   -- < 0: a force down
      pull_force = -scale
    end
    local init = {}
    for i, nm in ipairs(dof_names(d)) do init[nm] = u[i] * scale end
    sim.initial = init
    sim.duration = 6
    sim.warmup = 0
    t0 = 0
  end
  local res = simulate(t, r, sim)
  local ts = res:series("t")
  local rel = relative(d, res, grp)
  local i0 = 1
  while ts[i0] and ts[i0] < t0 do i0 = i0 + 1 end
  local ps = peaks(ts, rel, i0)
  -- frequency: whole cycles between the first and the last peak of the first's sign
  local same = {}
  for _, p in ipairs(ps) do if (p.a > 0) == (ps[1] and ps[1].a > 0) then same[#same + 1] = p end end
  local f, half = nil, false
  if #same >= 2 then f = (#same - 1) / (same[#same].t - same[1].t)
  elseif #ps >= 2 then
    -- a heavily damped bounce shows only half a cycle: time it by its half periods
    f = (#ps - 1) / (2 * (ps[#ps].t - ps[1].t))
    half = true
  end
  -- damping per cycle, both signs
  local cycles = {}
  for k = 1, #ps - 2 do
    local z, zl, delta = damping_of(math.abs(ps[k].a), math.abs(ps[k + 2].a))
    if z then cycles[#cycles + 1] = { t = ps[k].t, A1 = ps[k].a, A2 = ps[k + 2].a, zeta = z, zeta_logdec = zl, delta = delta } end
  end
  -- the mean damping ratio D: the first pair of each sign
  local D, Dl, nd = 0, 0, 0
  for k = 1, math.min(2, #cycles) do D, Dl, nd = D + cycles[k].zeta, Dl + cycles[k].zeta_logdec, nd + 1 end
  if nd == 0 and #ps >= 2 then
    -- no two peaks of one sign: the decrement of a whole cycle from its first half
    local delta = 2 * math.log(math.abs(ps[1].a) / math.abs(ps[2].a))
    D, Dl, nd = delta / math.sqrt(4 * math.pi ^ 2 + delta ^ 2), delta / (2 * math.pi), 1
    half = true
  end
  return { frequency = f, damping = nd > 0 and D / nd or nil, damping_logdec = nd > 0 and Dl / nd or nil,
           cycles = cycles, peaks = ps, t = ts, d = rel, t0 = t0, result = res, half_cycle = half,
           pull_force = pull_force }
end

local known = { group = 1, method = 1, footprint = 1 }
local methods = { step = 1, pulldown = 1, drop = 1 }

function M.run(t, o)
  o = o or {}
  if type(o) ~= "table" then err("argument must be a table of options (got %s)", type(o)) end
  for k in pairs(o) do
    if not known[k] then err("unknown option '%s' (options: footprint group method)", tostring(k)) end
  end
  local method = o.method or "pulldown"
  if not methods[method] then err("option 'method' must be \"step\", \"pulldown\" or \"drop\" (got %s)", tostring(method)) end
  local fp = o.footprint or 0.3
  if type(fp) ~= "number" or not (fp >= 0 and fp <= 2) then err("option 'footprint' must be a length in m, 0 .. 2") end
  local d = t:describe()
  local grp = find_group(t, d, o)
  local opts = { footprint = fp }
  local with = transient(t, d, grp, method, opts)
  -- the same test with the group's dampers removed (friction stays: it is
  -- part of a leaf spring, not a damper)
  local dn = t:describe()
  local all_damped = true
  for _, li in ipairs(grp.links) do
    if not (dn.links[li].c and dn.links[li].c > 0) then all_damped = false end
    dn.links[li].c = 0
  end
  local without = transient(truck.build(dn), d, grp, method, opts)
  local nodamp = without.damping or 0
  -- the linear model's mode with the most relative motion over the group
  local modal
  local ok, modes = pcall(t.modes, t)
  if ok then
    local _, _, row = dofs(d)
    local names = dof_names(d)
    local best = -1
    for _, m in ipairs(modes) do
      local q = {}
      for i, nm in ipairs(names) do q[i] = m.shape[nm] end
      local s = 0
      for _, li in ipairs(grp.links) do
        local l = d.links[li]
        s = s + math.abs(dot(row(l.upper, l.x, l.y, -1, row(l.lower, l.x, l.y, 1, {})), q))
      end
      -- the low-frequency bounce: below 5 Hz, the largest relative motion
      if m.f < 5 and s > best then best, modal = s, { f = m.f, fd = m.fd, zeta = m.zeta, dominant = m.dominant } end
    end
  end
  local checks = {
    { name = "bounce frequency (Hz)", value = with.frequency, limit = "<= 2.0",
      ok = with.frequency ~= nil and with.frequency <= LIMIT_F },
    { name = "damping ratio D, dampers working", value = with.damping, limit = "> 0.20",
      ok = with.damping ~= nil and with.damping > LIMIT_D },
    { name = "damping without dampers / D", value = with.damping and nodamp / with.damping, limit = "<= 0.50",
      ok = with.damping ~= nil and nodamp <= LIMIT_RATIO * with.damping },
    { name = "hydraulic dampers on every axle of the group", value = all_damped and 1 or 0, limit = "yes",
      ok = all_damped },
  }
  local passes = true
  for _, c in ipairs(checks) do passes = passes and c.ok end
  local out = {
    vehicle = d.name, method = method, group = grp.axles, chassis = grp.chassis, load = grp.load,
    frequency = with.frequency, damping = with.damping, damping_logdec = with.damping_logdec,
    damping_no_dampers = without.damping, damping_no_dampers_logdec = without.damping_logdec,
    cycles = with.cycles, cycles_no_dampers = without.cycles,
    half_cycle = with.half_cycle or nil, pull_force = with.pull_force,
    peaks = with.peaks, passes = passes, checks = checks, modal = modal,
    transient = { t = with.t, d = with.d, t0 = with.t0 },
    transient_no_dampers = { t = without.t, d = without.d, t0 = without.t0 },
  }
  return setmetatable(out, M.certificate_mt)
end

local function num(v, f) return v == nil and "-" or fmt(f or "%.4g", v) end

M.certificate_mt = {
  __name = "vrsh.roadfriendly",
  __tostring = function(r)
    local l = {
      fmt("Road-friendly suspension test (Council Directive 96/53/EC, Annex II), method %s", r.method),
      fmt("vehicle %s, axle group %s under %s, static load %.2f t", r.vehicle or "built", table.concat(r.group, "+"),
        r.chassis, r.load / 9.81 / 1000),
      fmt("  %-46s %10s %8s  %s", "check", "value", "limit", "result") }
    for _, c in ipairs(r.checks) do
      local v = c.name:find("hydraulic") and (c.ok and "yes" or "no") or num(c.value)
      l[#l + 1] = fmt("  %-46s %10s %8s  %s", c.name, v, c.limit, c.ok and "pass" or "FAIL")
    end
    l[#l + 1] = fmt("  damping, the regulation's form ln(A1/A2)/2pi: %s (without dampers %s)", num(r.damping_logdec),
      num(r.damping_no_dampers_logdec))
    if r.half_cycle then
      l[#l + 1] = "  (only half a cycle was seen: frequency and damping from its half period and peak ratio)"
    end
    if r.modal then
      l[#l + 1] = fmt("  linear model: %s at %.3f Hz (damped %.3f Hz), zeta %.3f", r.modal.dominant, r.modal.f,
        r.modal.fd, r.modal.zeta)
    end
    l[#l + 1] = r.passes and "VERDICT: road-friendly (equivalent to air suspension)" or "VERDICT: not road-friendly"
    return table.concat(l, "\n")
  end,
}

-- plot.roadfriendly(result, {file =, size =, title =, print =}): the
-- transient with its peaks and the envelope of the first cycle's decay
function M.plot(r, o)
  o = o or {}
  if getmetatable(r) ~= M.certificate_mt then
    error("plot.roadfriendly: argument 1 must be the result of t:roadfriendly", 2)
  end
  local tr = r.transient
  local c1 = { x = {}, y = {}, title = "relative displacement, dampers working (mm)", style = "lines" }
  for i, t in ipairs(tr.t) do if t >= tr.t0 then c1.x[#c1.x + 1] = t; c1.y[#c1.y + 1] = tr.d[i] * 1000 end end
  local c2 = { x = {}, y = {}, title = "without dampers (mm)", style = "lines" }
  local tn = r.transient_no_dampers
  for i, t in ipairs(tn.t) do if t >= tn.t0 then c2.x[#c2.x + 1] = t; c2.y[#c2.y + 1] = tn.d[i] * 1000 end end
  local cp = { x = {}, y = {}, title = "peaks", style = "points" }
  for _, p in ipairs(r.peaks) do cp.x[#cp.x + 1] = p.t; cp.y[#cp.y + 1] = p.a * 1000 end
  local curves = { c1, c2, cp }
  if r.damping and #r.peaks > 0 then
    -- the envelope A e^{-zeta w (t - t1)} with the measured damping and frequency
    local p1, w = r.peaks[1], 2 * math.pi * (r.frequency or 1)
    local s = r.damping * w / math.sqrt(1 - math.min(r.damping, 0.99) ^ 2)
    local ep, en = { x = {}, y = {}, title = "envelope", style = "lines" }, { x = {}, y = {}, style = "lines" }
    for k = 0, 100 do
      local t = p1.t + k * (c1.x[#c1.x] - p1.t) / 100
      local a = math.abs(p1.a) * math.exp(-s * (t - p1.t)) * 1000
      ep.x[#ep.x + 1], ep.y[#ep.y + 1] = t, a
      en.x[#en.x + 1], en.y[#en.y + 1] = t, -a
    end
    curves[#curves + 1], curves[#curves + 2] = ep, en
  end
  return require("vrsh.plot").curves { curves = curves, file = o.file, size = o.size, print = o.print,
    xlabel = "time (s)", ylabel = "axle to chassis (mm)", style = "lines",
    title = o.title or fmt("road-friendly test (%s): f %s Hz, D %s", r.method, num(r.frequency, "%.3f"),
      num(r.damping, "%.3f")) }
end

return M
