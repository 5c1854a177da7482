-- tests/ref/vehicle_cases.lua — vehicle layouts (VEHICLES.md §2 descriptions)
-- and test roads shared by tests/test_vehicle_ref.lua and the C comparison
-- (tests/pending_vehicles_c.lua).  Plain data and plain Lua; the values are
-- representative, chosen so that the roads below reach lift-off and the bump
-- stops.  Every call returns fresh tables (tests may modify them).
local C = {}

-- append every element of b to a
local function append(a, b)
  for _, v in ipairs(b) do a[#a + 1] = v end
  return a
end

-- a 2-axle rigid truck (VEHICLES.md §2's example): body on two beam axles,
-- leaf springs with friction and bump stops
function C.rigid2()
  local d = {
    name = "rigid2",
    bodies = {
      { name = "body", mass = 14000, Iy = 45000, Ix = 8000, x = 2.1 },
      { name = "axle1", mass = 650, Ix = 350, x = 0 },
      { name = "axle2", mass = 1100, Ix = 600, x = 5.0 },
    },
    links = {}, tyres = {},
  }
  for _, s in ipairs { { "L", 1 }, { "R", -1 } } do
    append(d.links, {
      { name = "1" .. s[1], upper = "body", lower = "axle1", x = 0, y = 0.9 * s[2],
        k = 2.5e5, c = 1.2e4, mu = 0.05, fd = 0.08, kbs = 2.5e6 },
      { name = "2" .. s[1], upper = "body", lower = "axle2", x = 5.0, y = 0.95 * s[2],
        k = 5.0e5, c = 2.0e4, mu = 0.06, fd = 0.07, kbs = 5.0e6 },
    })
  end
  -- tyres in the order 1L 1R 2L 2R
  for _, a in ipairs { { "1", "axle1", 0, 1.0, 9e5, 1.1e3 }, { "2", "axle2", 5.0, 0.9, 1.8e6, 2.4e3 } } do
    for _, s in ipairs { { "L", 1 }, { "R", -1 } } do
      d.tyres[#d.tyres + 1] = { name = a[1] .. s[1], body = a[2], x = a[3], y = a[4] * s[2], k = a[5], c = a[6] }
    end
  end
  -- links in the order 1L 1R 2L 2R
  table.sort(d.links, function(p, q) return p.name < q.name end)
  return d
end

-- a tractor-semitrailer with the semitrailer on three independent axles (a
-- statically indeterminate tridem).  Covers: `friction` instead of mu with its
-- own vmu (drive axle), a link with fd but no bump stop (tridem axle t3), a
-- body without a roll DOF (axle t2), default link names (the fifth wheel),
-- unnamed tyres of t3 (default names = index), and a reference point 1.2 m
-- ahead of the front axle (x0 = 1.2: the road positions are x − x0).
function C.semi3()
  local d = {
    name = "semi3", g = 9.81, vmu = 0.01,
    bodies = {
      { name = "tractor", mass = 6000, Iy = 2.5e4, Ix = 4.0e3, x = 1.2 },
      { name = "trailer", mass = 24000, Iy = 3.5e5, Ix = 2.8e4, x = 8.5 },
      { name = "steer", mass = 600, Ix = 350, x = 0 },
      { name = "drive", mass = 1000, Ix = 600, x = 3.8 },
      { name = "t1", mass = 700, Ix = 400, x = 11.5 },
      { name = "t2", mass = 700, x = 12.81 },
      { name = "t3", mass = 700, Ix = 400, x = 14.12 },
    },
    links = {}, tyres = {},
  }
  for _, s in ipairs { { "L", 1 }, { "R", -1 } } do
    append(d.links, {
      { name = "s" .. s[1], upper = "tractor", lower = "steer", x = 0, y = 0.85 * s[2],
        k = 2.0e5, c = 1.2e4, mu = 0.05, fd = 0.08, kbs = 2.0e6 },
      { name = "d" .. s[1], upper = "tractor", lower = "drive", x = 3.8, y = 0.95 * s[2],
        k = 8.0e5, c = 2.5e4, friction = 800, vmu = 0.02, fd = 0.06, kbs = 8.0e6 },
      { name = "t1" .. s[1], upper = "trailer", lower = "t1", x = 11.5, y = 0.95 * s[2],
        k = 4.0e5, c = 1.5e4, mu = 0.06, fd = 0.06, kbs = 4.0e6 },
      { name = "t2" .. s[1], upper = "trailer", lower = "t2", x = 12.81, y = 0.95 * s[2],
        k = 4.5e5, c = 1.5e4, mu = 0.06, fd = 0.06, kbs = 4.0e6 },
      { name = "t3" .. s[1], upper = "trailer", lower = "t3", x = 14.12, y = 0.95 * s[2],
        k = 6.0e5, c = 1.8e4, mu = 0.04, fd = 0.05 },
    })
  end
  -- order: sL sR dL dR t1L t1R t2L t2R t3L t3R, then the fifth wheel (unnamed)
  local rank = { s = 1, d = 2, t1 = 3, t2 = 4, t3 = 5 }
  table.sort(d.links, function(p, q)
    local a, b = rank[p.name:sub(1, -2)], rank[q.name:sub(1, -2)]
    if a ~= b then return a < b end
    return p.name:sub(-1) == "L" and q.name:sub(-1) == "R"
  end)
  append(d.links, {
    { upper = "trailer", lower = "tractor", x = 3.5, y = 0.5, k = 1.0e7, c = 5.0e4 },
    { upper = "trailer", lower = "tractor", x = 3.5, y = -0.5, k = 1.0e7, c = 5.0e4 },
  })
  local axles = {
    { "1", "steer", 0, 1.0, 9e5, 1.1e3 }, { "2", "drive", 3.8, 0.9, 1.8e6, 2.4e3 },
    { "3", "t1", 11.5, 0.9, 1.6e6, 2.2e3 }, { "4", "t2", 12.81, 0.9, 1.6e6, 2.2e3 },
    { "5", "t3", 14.12, 0.9, 1.7e6, 2.2e3 },
  }
  for _, a in ipairs(axles) do
    for _, s in ipairs { { "L", 1 }, { "R", -1 } } do
      local t = { name = a[1] .. s[1], body = a[2], x = a[3], y = a[4] * s[2], k = a[5], c = a[6] }
      if a[2] == "t3" then t.name = nil end          -- default names "9", "10"
      d.tyres[#d.tyres + 1] = t
    end
  end
  for _, kind in ipairs { "bodies", "links", "tyres" } do
    for _, e in ipairs(d[kind]) do e.x = e.x + 1.2 end
  end
  return d
end

-- a 3-axle rigid truck (front axle, tandem of two independent axles) with a
-- 0.3 m tyre footprint on every tyre; the four tandem tyres are explicitly
-- axle 2 (one axle group), so the truck has axles 1 and 2.
function C.rigid3fp(footprint)
  footprint = footprint or 0.3
  local d = {
    name = "rigid3fp",
    bodies = {
      { name = "body", mass = 16000, Iy = 6.0e4, Ix = 9.0e3, x = 3.0 },
      { name = "front", mass = 650, Ix = 350, x = 0 },
      { name = "rear1", mass = 900, Ix = 500, x = 4.35 },
      { name = "rear2", mass = 900, Ix = 500, x = 5.65 },
    },
    links = {}, tyres = {},
  }
  local L = {
    { "f", "front", 0, 0.9, 2.8e5, 1.3e4, 0.05, 0.08, 2.8e6 },
    { "r1", "rear1", 4.35, 0.95, 4.5e5, 1.6e4, 0.06, 0.06, 4.5e6 },
    { "r2", "rear2", 5.65, 0.95, 4.5e5, 1.6e4, 0.06, 0.06, 4.5e6 },
  }
  for _, l in ipairs(L) do
    for _, s in ipairs { { "L", 1 }, { "R", -1 } } do
      d.links[#d.links + 1] = { name = l[1] .. s[1], upper = "body", lower = l[2], x = l[3], y = l[4] * s[2],
                                k = l[5], c = l[6], mu = l[7], fd = l[8], kbs = l[9] }
    end
  end
  local T = { { "1", "front", 0, 1.0, 9e5, 1.1e3 }, { "2", "rear1", 4.35, 0.9, 1.8e6, 2.4e3, 2 },
              { "3", "rear2", 5.65, 0.9, 1.8e6, 2.4e3, 2 } }
  for _, a in ipairs(T) do
    for _, s in ipairs { { "L", 1 }, { "R", -1 } } do
      d.tyres[#d.tyres + 1] = { name = a[1] .. s[1], body = a[2], x = a[3], y = a[4] * s[2], k = a[5], c = a[6],
                                footprint = footprint, axle = a[7] }
    end
  end
  return d
end

---------------------------------------------------------------------------
-- roads: uniform samples from x = 0 (x, left, right, dx)
---------------------------------------------------------------------------
local function cosine_bump(xx, x0, h, lb)
  if xx > x0 and xx < x0 + lb then return h / 2 * (1 - math.cos(2 * math.pi * (xx - x0) / lb)) end
  return 0
end

-- test_reference.lua's deterministic nonlinear road: a few sines per track
-- and a 16 cm cosine bump (2 m long) at x = 30 m (left) / 31 m (right, 80 %);
-- 80.02 m long so the default end falls between samples
function C.bumpy(scale)
  scale = scale or 1
  local dx, n = 0.02, 4002
  local x, L, R = {}, {}, {}
  for i = 1, n do
    local xx = (i - 1) * dx
    x[i] = xx
    L[i] = scale * (0.004 * math.sin(2 * math.pi * xx / 7.3) + 0.003 * math.sin(2 * math.pi * xx / 2.1 + 1)
      + 0.002 * math.sin(2 * math.pi * xx / 1.13 + 2) + cosine_bump(xx, 30, 0.16, 2))
    R[i] = scale * (0.005 * math.sin(2 * math.pi * xx / 5.9 + 0.5) + 0.002 * math.sin(2 * math.pi * xx / 1.7 + 2)
      + 0.0015 * math.sin(2 * math.pi * xx / 0.93) + cosine_bump(xx, 31, 0.128, 2))
  end
  return x, L, R, dx
end

-- steps: left track up 9 cm at 20 m and back down at 27 m, right track up
-- 5 cm at 20.5 m (and staying up), on top of a small sine; dx = 1 cm
function C.steps()
  local dx, n = 0.01, 6001          -- 60 m
  local x, L, R = {}, {}, {}
  for i = 1, n do
    local xx = (i - 1) * dx
    x[i] = xx
    local s = 0.002 * math.sin(2 * math.pi * xx / 3.1)
    L[i] = s + ((xx >= 20 and xx < 27) and 0.09 or 0)
    R[i] = s + ((xx >= 20.5) and 0.05 or 0)
  end
  return x, L, R, dx
end

---------------------------------------------------------------------------
-- invalid descriptions: { what =, desc =, where =, label = }: `where` is the
-- text the reference's error contains, `label` the part any implementation's
-- error must contain: the element (VEHICLES.md §2: errors name the element;
-- checked in the order top level, bodies, links, tyres, statics), the field
-- for top-level errors, or the whole text where the spec gives it.
---------------------------------------------------------------------------
function C.bad()
  local list = {}
  local function case(what, where, mutate, label)
    local d = C.rigid2()
    mutate(d)
    label = label or where:match("^(%a+%[%d+%] %('[^']*'%))") or where:match("^(%a+%[%d+%])") or where
    list[#list + 1] = { what = what, desc = d, where = where, label = label }
  end
  case("unknown top-level field", "unknown field 'gravity'", function(d) d.gravity = 9.81 end, "gravity")
  case("g = 0", "g must be > 0", function(d) d.g = 0 end, "g")
  case("vmu < 0", "vmu", function(d) d.vmu = -1 end, "vmu")
  case("no tyres", "tyres", function(d) d.tyres = {} end, "tyres")
  case("mass < 0", "bodies[2] ('axle1')", function(d) d.bodies[2].mass = -1 end)
  case("Iy = 0", "bodies[1] ('body')", function(d) d.bodies[1].Iy = 0 end)
  case("duplicate body", "bodies[3] ('axle1')", function(d) d.bodies[3].name = "axle1" end)
  case("body without x", "bodies[2] ('axle1')", function(d) d.bodies[2].x = nil end)
  case("body without name", "bodies[3]", function(d) d.bodies[3].name = nil end)
  case("unknown body field", "bodies[1] ('body')", function(d) d.bodies[1].maas = 1 end)
  case("lower body not found", "links[3] ('2L'): lower body 'axel2' not found (did you mean 'axle2'?)",
    function(d) d.links[3].lower = "axel2" end,   -- the contract's wording
    "truck.build: links[3] ('2L'): lower body 'axel2' not found (did you mean 'axle2'?)")
  case("link to itself", "links[1] ('1L')", function(d) d.links[1].lower = "body" end)
  case("kbs without fd", "links[2] ('1R')", function(d) d.links[2].fd = nil end)
  case("mu and friction", "links[1] ('1L')", function(d) d.links[1].friction = 100 end)
  case("fd = 0", "links[4] ('2R')", function(d) d.links[4].fd = 0 end)
  case("k < 0", "links[2] ('1R')", function(d) d.links[2].k = -1 end)
  case("c NaN", "links[1] ('1L')", function(d) d.links[1].c = 0 / 0 end)
  case("duplicate link name", "links[2] ('1L')", function(d) d.links[2].name = "1L" end)
  case("link vmu = 0", "links[3] ('2L')", function(d) d.links[3].vmu = 0 end)
  case("link without y", "links[4] ('2R')", function(d) d.links[4].y = nil end)
  case("tyre without k", "tyres[1] ('1L')", function(d) d.tyres[1].k = nil end)
  case("tyre body not found", "tyres[3] ('2L'): body 'axel2' not found", function(d) d.tyres[3].body = "axel2" end)
  case("y = 0 without track", "tyres[2] ('1R')", function(d) d.tyres[2].y = 0 end)
  case("bad track", "tyres[1] ('1L')", function(d) d.tyres[1].track = "middle" end)
  case("footprint < 0", "tyres[4] ('2R')", function(d) d.tyres[4].footprint = -0.1 end)
  case("unknown tyre field", "tyres[1] ('1L')", function(d) d.tyres[1].stiffness = 1 end)
  case("duplicate tyre", "tyres[4] ('2L')", function(d) d.tyres[4].name = "2L" end)
  case("tyre c < 0", "tyres[2] ('1R')", function(d) d.tyres[2].c = -5 end)
  case("links before tyres", "links[2] ('1R')", function(d) d.links[2].k = -1; d.tyres[1].k = -1 end)
  case("bodies before links", "bodies[1] ('body')", function(d) d.bodies[1].mass = 0; d.links[1].k = -1 end)
  -- statics (§4)
  case("pitch not held", "body 'body' pitch is not held", function(d)
    d.links[1].x, d.links[1].lower = 5.0, "axle2"
    d.links[2].x, d.links[2].lower = 5.0, "axle2"
  end)
  case("roll not held", "body 'body' roll is not held", function(d)
    for _, l in ipairs(d.links) do l.y = 0 end
  end)
  case("tyre lifted statically", "tyres[3] ('2L')", function(d) d.bodies[1].x = -4 end)
  case("mu without static force", "links[5]", function(d)
    d.links[5] = { upper = "body", lower = "axle1", x = 0, y = 0, k = 0, mu = 0.05 }
  end)
  return list
end

return C
