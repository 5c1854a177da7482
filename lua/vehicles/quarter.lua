-- lua/vehicles/quarter.lua — a quarter-truck check vehicle: one sprung mass
-- (bounce only) on one suspension link over one unsprung mass (bounce only) on
-- one tyre in the left track.  A textbook 2-DOF quarter car with heavy-truck
-- values, for checks against closed forms (tests/*vehicles_lib.lua).
-- Values: representative of one wheel station of a loaded heavy truck (body
-- bounce 1.93 Hz, wheel hop 12.41 Hz undamped); none is from a named source.
-- Static loads (g = 9.81): tyre (5000 kg) 49050 N = 5.00 t; link 44145 N.
-- The one "axle" is one wheel: its ESAL (scenarios/vehicles.lua) is that of a
-- 49 kN axle.
-- Linearised at rest (friction as the damper mu*S/vmu): the fastest mode has
-- |lambda| = 78 1/s, so RK4 at dt = 1 ms has |lambda| dt = 0.08 (its limit is
-- about 2.8; the paper's truck: 1567 1/s, 1.57); with mu = 0.05, 501 1/s.
return {
  name = "quarter",
  description = "quarter-truck check vehicle: 4.5 t sprung on 0.5 t unsprung, one tyre",
  source = "representative (textbook 2-DOF quarter car with heavy-truck values)",
  params = {
    -- name, default, unit,    meaning,                                   source[, rule]
    { "M",  4500,  "kg",    "sprung mass",                               "representative" },
    { "m",  500,   "kg",    "unsprung mass (axle end, wheel, brake)",    "representative" },
    { "K",  1.0e6, "N/m",   "suspension stiffness",                      "representative" },
    { "C",  2.5e4, "N s/m", "suspension damping (about 0.19 of critical for the sprung mode)", "representative", ">=0" },
    { "mu", 0,     "-",     "suspension friction coefficient (share of the static link force)",
                                                                         "representative (off by default)", ">=0" },
    { "KT", 2.0e6, "N/m",   "tyre radial stiffness (a dual pair)",       "representative" },
    { "CT", 0,     "N s/m", "tyre radial damping",                       "representative (neglected by default)", ">=0" },
  },
  families = {
    M = { "M" }, m = { "m" }, K = { "K" }, C = { "C" }, mu = { "mu" }, KT = { "KT" }, CT = { "CT" },
  },
  vehicle = {
    g = 9.81, vmu = 0.01,              -- vmu: the paper's truck's (vrsh-model(7), THE PAPER'S TRUCK, assumed)
    bodies = {
      { name = "body", mass = "M", x = 0 },
      { name = "axle", mass = "m", x = 0 },
    },
    links = {
      { name = "1", upper = "body", lower = "axle", x = 0, y = 0, k = "K", c = "C", mu = "mu" },
    },
    tyres = {
      { name = "1", body = "axle", x = 0, y = 0, track = "left", k = "KT", c = "CT" },
    },
  },
}
