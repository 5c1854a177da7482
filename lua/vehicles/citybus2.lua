-- lua/vehicles/citybus2.lua — a 2-axle 12 m city bus at 18 t gross (fully
-- loaded) on air springs: a rigid front axle with single tyres and a rigid
-- rear drive axle with dual tyres (lumped per side), low friction, dampers,
-- bump stops.
-- Sources: the tyre values are the paper's (Le Van Quynh et al. 2011, Tab. 1:
-- its steer tyre and its dual tyres); the gross weight and axle loads are held
-- to Council Directive 96/53/EC (2-axle motor vehicle 18 t, single non-driving
-- axle 10 t, driving axle 11.5 t); everything else is representative (not
-- from a named source).  Undamped modes of the linearised model: body 0.68
-- (roll; no anti-roll bar is modelled), 0.95 and 1.10 Hz, softer than a
-- truck's; axles 9.0-11.9 Hz.
-- Static loads with the defaults (g = 9.81, statically determinate; K u = f):
--   axle 1: 7.00 t (68.7 kN), axle 2: 11.00 t (107.9 kN); 18.00 t in all.
-- Linearised at rest (friction as the damper mu*S/vmu): the fastest mode has
-- |lambda| = 122 1/s, so RK4 at dt = 1 ms has |lambda| dt = 0.12 (its limit is
-- about 2.8; the paper's truck: 1567 1/s, 1.57).
return {
  name = "citybus2",
  description = "2-axle city bus, 12 m, 18 t gross (fully loaded), air springs",
  source = "representative, with the tyres of Le Van Quynh et al. 2011 (Tab. 1) "
    .. "and the axle loads within Council Directive 96/53/EC",
  params = {
    -- name,  default,   unit,     meaning,                                         source[, rule]
    { "M",    16050,     "kg",     "sprung mass (body, passengers)",                "representative (18 t gross, the 96/53/EC 2-axle limit)" },
    { "Iy",   1.8e5,     "kg m^2", "sprung pitch inertia",                          "representative (radius of gyration 3.35 m on a 12 m body)" },
    { "Ix",   1.5e4,     "kg m^2", "sprung roll inertia",                           "representative (radius of gyration 0.97 m)" },
    { "m1",   650,       "kg",     "front axle with wheels and brakes",             "representative" },
    { "m2",   1300,      "kg",     "rear (drive, portal) axle with dual wheels",    "representative" },
    { "I1x",  380,       "kg m^2", "front axle roll inertia",                       "representative" },
    { "I2x",  800,       "kg m^2", "rear axle roll inertia",                        "representative" },
    { "a",    3.566,     "m",      "front axle to sprung CG",                       "representative (front axle about 7.0 t)" },
    { "b",    2.334,     "m",      "sprung CG to rear axle (wheelbase a + b)",      "representative (5.9 m wheelbase)" },
    { "bs1",  0.60,      "m",      "half-spacing of the front air springs",         "representative" },
    { "bs2",  0.55,      "m",      "half-spacing of the rear air springs",          "representative" },
    { "bt1",  1.05,      "m",      "half-track of the front tyres",                 "representative (2.1 m track)" },
    { "bt2",  0.90,      "m",      "half-track of the rear dual-tyre centres",      "representative (1.8 m)" },
    { "K1",   1.8e5,     "N/m",    "front air-spring stiffness per side",           "representative" },
    { "C1",   1.2e4,     "N s/m",  "front damping per side",                        "representative (about 0.25 of critical)", ">=0" },
    { "mu1",  0,         "-",      "front friction coefficient",                         "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd1",  0.07,      "m",      "front jounce clearance before the bump stop",   "representative" },
    { "Kbs1", 1.8e6,     "N/m",    "front bump-stop stiffness per side",            "representative (10 x K1)", ">=0" },
    { "K2",   2.7e5,     "N/m",    "rear air-spring stiffness per side",            "representative" },
    { "C2",   2.4e4,     "N s/m",  "rear damping per side",                         "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "mu2",  0,         "-",      "rear friction coefficient",                          "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd2",  0.07,      "m",      "rear jounce clearance before the bump stop",    "representative" },
    { "Kbs2", 2.7e6,     "N/m",    "rear bump-stop stiffness per side",             "representative (10 x K2)", ">=0" },
    { "KT1",  8.9665e5,  "N/m",    "front tyre stiffness per side (single tyre)",   "Le Van Quynh et al. 2011, Tab. 1 (KT1)" },
    { "CT1",  1.105e3,   "N s/m",  "front tyre damping per side",                   "Le Van Quynh et al. 2011, Tab. 1 (CT1)", ">=0" },
    { "KT2",  1.7933e6,  "N/m",    "rear tyre stiffness per side (dual pair)",      "Le Van Quynh et al. 2011, Tab. 1 (KT2)" },
    { "CT2",  2.414e3,   "N s/m",  "rear tyre damping per side",                    "Le Van Quynh et al. 2011, Tab. 1 (CT2)", ">=0" },
  },
  families = {
    M = { "M", "Iy", "Ix" }, m = { "m1", "m2", "I1x", "I2x" },
    K = { "K1", "K2" }, C = { "C1", "C2" }, mu = { "mu1", "mu2" }, fd = { "fd1", "fd2" },
    Kbs = { "Kbs1", "Kbs2" }, KT = { "KT1", "KT2" }, CT = { "CT1", "CT2" },
  },
  vehicle = {
    g = 9.81, vmu = 0.01,              -- vmu: the paper's truck's (vrsh-model(7), THE PAPER'S TRUCK, assumed)
    bodies = {
      { name = "body",  mass = "M",  Iy = "Iy", Ix = "Ix", x = "a" },
      { name = "axle1", mass = "m1", Ix = "I1x", x = 0 },
      { name = "axle2", mass = "m2", Ix = "I2x", x = "a + b" },
    },
    links = {
      { name = "1L", upper = "body", lower = "axle1", x = 0, y = "bs1",  k = "K1", c = "C1", mu = "mu1", fd = "fd1", kbs = "Kbs1" },
      { name = "1R", upper = "body", lower = "axle1", x = 0, y = "-bs1", k = "K1", c = "C1", mu = "mu1", fd = "fd1", kbs = "Kbs1" },
      { name = "2L", upper = "body", lower = "axle2", x = "a + b", y = "bs2",  k = "K2", c = "C2", mu = "mu2", fd = "fd2", kbs = "Kbs2" },
      { name = "2R", upper = "body", lower = "axle2", x = "a + b", y = "-bs2", k = "K2", c = "C2", mu = "mu2", fd = "fd2", kbs = "Kbs2" },
    },
    tyres = {
      { name = "1L", body = "axle1", x = 0, y = "bt1",  k = "KT1", c = "CT1" },
      { name = "1R", body = "axle1", x = 0, y = "-bt1", k = "KT1", c = "CT1" },
      { name = "2L", body = "axle2", x = "a + b", y = "bt2",  k = "KT2", c = "CT2" },
      { name = "2R", body = "axle2", x = "a + b", y = "-bt2", k = "KT2", c = "CT2" },
    },
  },
}
