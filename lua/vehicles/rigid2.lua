-- lua/vehicles/rigid2.lua — a 2-axle rigid truck at 18 t gross on steel leaf
-- springs with interleaf friction and bump stops; single steer tyres, the rear
-- dual tyres of each side lumped into one.
-- Sources: the tyre values and friction coefficients are the paper's (Le Van
-- Quynh et al. 2011, Tab. 1: its steer tyre, its dual tyres, its leaf-spring
-- mu); the gross weight and axle loads are held to the limits of Council
-- Directive 96/53/EC (2-axle motor vehicle 18 t, single non-driving axle 10 t,
-- driving axle 11.5 t); everything else is representative (not from a named
-- source).  Undamped modes of the linearised model: body 0.99 (roll), 1.39 and
-- 1.60 Hz; axles 9.3-11.3 Hz.
-- Static loads with the defaults (g = 9.81, statically determinate; K u = f):
--   axle 1: 7.00 t (68.7 kN), axle 2: 11.00 t (107.9 kN); 18.00 t in all.
-- Linearised at rest (friction as the damper mu*S/vmu): the fastest mode has
-- |lambda| = 604 1/s, so RK4 at dt = 1 ms has |lambda| dt = 0.60 (its limit is
-- about 2.8; the paper's truck: 1567 1/s, 1.57).
return {
  name = "rigid2",
  description = "2-axle rigid truck, 18 t gross, steel leaf springs (friction, bump stops)",
  source = "representative, with the tyres and leaf friction of Le Van Quynh et al. 2011 (Tab. 1) "
    .. "and the axle loads within Council Directive 96/53/EC",
  params = {
    -- name,  default,   unit,     meaning,                                         source[, rule]
    { "M",    16150,     "kg",     "sprung mass (chassis, body, payload)",          "representative (18 t gross, the 96/53/EC 2-axle limit)" },
    { "Iy",   8.0e4,     "kg m^2", "sprung pitch inertia",                          "representative (radius of gyration 2.2 m)" },
    { "Ix",   1.2e4,     "kg m^2", "sprung roll inertia",                           "representative (radius of gyration 0.86 m)" },
    { "m1",   700,       "kg",     "front (steer) axle with wheels and brakes",     "representative" },
    { "m2",   1150,      "kg",     "rear (drive) axle with dual wheels",            "representative" },
    { "I1x",  400,       "kg m^2", "front axle roll inertia",                       "representative (cf. the paper's assumed 350)" },
    { "I2x",  700,       "kg m^2", "rear axle roll inertia",                        "representative" },
    { "a",    3.05,      "m",      "front axle to sprung CG",                       "representative (front axle 7.0 t)" },
    { "b",    1.95,      "m",      "sprung CG to rear axle (wheelbase a + b)",      "representative (5.0 m wheelbase)" },
    { "bs1",  0.50,      "m",      "half-spacing of the front springs",             "representative" },
    { "bs2",  0.55,      "m",      "half-spacing of the rear springs",              "representative" },
    { "bt1",  1.02,      "m",      "half-track of the front tyres",                 "representative (2.04 m track)" },
    { "bt2",  0.92,      "m",      "half-track of the rear dual-tyre centres",      "representative (1.84 m)" },
    { "K1",   3.0e5,     "N/m",    "front leaf-spring stiffness per side",          "representative" },
    { "C1",   1.2e4,     "N s/m",  "front damping per side",                        "representative (about 0.2 of critical)", ">=0" },
    { "mu1",  0.05,      "-",      "front leaf-spring friction coefficient",        "Le Van Quynh et al. 2011, Tab. 1 (front)", ">=0" },
    { "fd1",  0.08,      "m",      "front jounce clearance before the bump stop",   "representative (the paper's truck's assumed fd1, vrsh-model(7))" },
    { "Kbs1", 3.0e6,     "N/m",    "front bump-stop stiffness per side",            "representative (10 x K1, as vrsh-model(7) assumes for the paper's truck)", ">=0" },
    { "K2",   6.0e5,     "N/m",    "rear leaf-spring stiffness per side",           "representative" },
    { "C2",   2.0e4,     "N s/m",  "rear damping per side",                         "representative (about 0.2 of critical)", ">=0" },
    { "mu2",  0.06,      "-",      "rear leaf-spring friction coefficient",         "Le Van Quynh et al. 2011, Tab. 1 (drive)", ">=0" },
    { "fd2",  0.06,      "m",      "rear jounce clearance before the bump stop",    "representative (the paper's truck's assumed fd2, vrsh-model(7))" },
    { "Kbs2", 6.0e6,     "N/m",    "rear bump-stop stiffness per side",             "representative (10 x K2, as vrsh-model(7) assumes for the paper's truck)", ">=0" },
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
