-- lua/vehicles/rigid3.lua — a 3-axle rigid truck (6x4) at 26 t gross: a steer
-- axle on steel leaf springs (friction, bump stops) and a rear tandem of two
-- independent drive axles on air springs (low friction, dampers, bump stops),
-- each axle its own body (bounce and roll).  With three independent axles under
-- one rigid body the statics are indeterminate: the axle loads are those the
-- stiffnesses share (vrsh-model(7), STATIC EQUILIBRIUM), as for a tandem without load-sharing linkage.
-- Sources: the tyre values and the leaf-spring mu are the paper's (Le Van Quynh
-- et al. 2011, Tab. 1); the gross weight and axle loads are held to Council
-- Directive 96/53/EC (3-axle motor vehicle 26 t when the driving axles have twin
-- tyres and air suspension; tandem 1.3-1.8 m apart 19 t on the same terms;
-- single non-driving axle 10 t); everything else is representative (not from a
-- named source).  Undamped modes of the linearised model: body 0.94, 1.18 and
-- 1.36 Hz; axles 9.2-11.1 Hz.
-- Static loads with the defaults (g = 9.81, stiffness-shared; K u = f):
--   axle 1: 7.53 t (73.9 kN), axle 2: 9.23 t (90.5 kN), axle 3: 9.24 t (90.7 kN);
--   tandem 18.47 t; 26.00 t in all.
-- Linearised at rest (friction as the damper mu*S/vmu): the fastest mode has
-- |lambda| = 516 1/s, so RK4 at dt = 1 ms has |lambda| dt = 0.52 (its limit is
-- about 2.8; the paper's truck: 1567 1/s, 1.57).
return {
  name = "rigid3",
  description = "3-axle rigid truck (6x4), 26 t gross, leaf-sprung steer axle, air-sprung tandem of independent axles",
  source = "representative, with the tyres and leaf friction of Le Van Quynh et al. 2011 (Tab. 1) "
    .. "and the axle loads within Council Directive 96/53/EC",
  params = {
    -- name,  default,   unit,     meaning,                                         source[, rule]
    { "M",    22750,     "kg",     "sprung mass (chassis, body, payload)",          "representative (26 t gross, the 96/53/EC 3-axle limit with air suspension)" },
    { "Iy",   1.5e5,     "kg m^2", "sprung pitch inertia",                          "representative (radius of gyration 2.6 m)" },
    { "Ix",   1.8e4,     "kg m^2", "sprung roll inertia",                           "representative (radius of gyration 0.89 m)" },
    { "m1",   750,       "kg",     "front (steer) axle with wheels and brakes",     "representative" },
    { "m2",   1250,      "kg",     "first drive axle with dual wheels",             "representative" },
    { "m3",   1250,      "kg",     "second drive axle with dual wheels",            "representative" },
    { "I1x",  420,       "kg m^2", "front axle roll inertia",                       "representative" },
    { "I2x",  750,       "kg m^2", "first drive axle roll inertia",                 "representative" },
    { "I3x",  750,       "kg m^2", "second drive axle roll inertia",                "representative" },
    { "a",    3.30,      "m",      "front axle to sprung CG",                       "representative (front axle about 7.5 t)" },
    { "b",    1.40,      "m",      "sprung CG to the tandem centre",                "representative (4.7 m to the tandem centre)" },
    { "d",    1.35,      "m",      "tandem axle spread",                            "representative (within 96/53/EC's 1.3-1.8 m tandem class)" },
    { "bs1",  0.50,      "m",      "half-spacing of the front springs",             "representative" },
    { "bs2",  0.60,      "m",      "half-spacing of the air springs, both drive axles", "representative" },
    { "bt1",  1.02,      "m",      "half-track of the front tyres",                 "representative (2.04 m track)" },
    { "bt2",  0.92,      "m",      "half-track of the rear dual-tyre centres",      "representative (1.84 m)" },
    { "K1",   3.5e5,     "N/m",    "front leaf-spring stiffness per side",          "representative" },
    { "C1",   1.3e4,     "N s/m",  "front damping per side",                        "representative (about 0.2 of critical)", ">=0" },
    { "mu1",  0.05,      "-",      "front leaf-spring friction coefficient",        "Le Van Quynh et al. 2011, Tab. 1 (front)", ">=0" },
    { "fd1",  0.08,      "m",      "front jounce clearance before the bump stop",   "representative (the paper's truck's assumed fd1, vrsh-model(7))" },
    { "Kbs1", 3.5e6,     "N/m",    "front bump-stop stiffness per side",            "representative (10 x K1, as vrsh-model(7) assumes for the paper's truck)", ">=0" },
    { "K2",   3.5e5,     "N/m",    "air-spring stiffness per side, axle 2",         "representative" },
    { "C2",   2.4e4,     "N s/m",  "damping per side, axle 2",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "mu2",  0,         "-",      "friction coefficient, axle 2",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd2",  0.07,      "m",      "jounce clearance before the bump stop, axle 2", "representative" },
    { "Kbs2", 3.5e6,     "N/m",    "bump-stop stiffness per side, axle 2",          "representative (10 x K2)", ">=0" },
    { "K3",   3.5e5,     "N/m",    "air-spring stiffness per side, axle 3",         "representative" },
    { "C3",   2.4e4,     "N s/m",  "damping per side, axle 3",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "mu3",  0,         "-",      "friction coefficient, axle 3",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd3",  0.07,      "m",      "jounce clearance before the bump stop, axle 3", "representative" },
    { "Kbs3", 3.5e6,     "N/m",    "bump-stop stiffness per side, axle 3",          "representative (10 x K3)", ">=0" },
    { "KT1",  8.9665e5,  "N/m",    "front tyre stiffness per side (single tyre)",   "Le Van Quynh et al. 2011, Tab. 1 (KT1)" },
    { "CT1",  1.105e3,   "N s/m",  "front tyre damping per side",                   "Le Van Quynh et al. 2011, Tab. 1 (CT1)", ">=0" },
    { "KT2",  1.7933e6,  "N/m",    "axle 2 tyre stiffness per side (dual pair)",    "Le Van Quynh et al. 2011, Tab. 1 (KT2)" },
    { "CT2",  2.414e3,   "N s/m",  "axle 2 tyre damping per side",                  "Le Van Quynh et al. 2011, Tab. 1 (CT2)", ">=0" },
    { "KT3",  1.7933e6,  "N/m",    "axle 3 tyre stiffness per side (dual pair)",    "Le Van Quynh et al. 2011, Tab. 1 (KT3)" },
    { "CT3",  2.414e3,   "N s/m",  "axle 3 tyre damping per side",                  "Le Van Quynh et al. 2011, Tab. 1 (CT3)", ">=0" },
  },
  families = {
    M = { "M", "Iy", "Ix" }, m = { "m1", "m2", "m3", "I1x", "I2x", "I3x" },
    K = { "K1", "K2", "K3" }, C = { "C1", "C2", "C3" }, mu = { "mu1", "mu2", "mu3" }, fd = { "fd1", "fd2", "fd3" },
    Kbs = { "Kbs1", "Kbs2", "Kbs3" }, KT = { "KT1", "KT2", "KT3" }, CT = { "CT1", "CT2", "CT3" },
  },
  vehicle = {
    g = 9.81, vmu = 0.01,              -- vmu: the paper's truck's (vrsh-model(7), THE PAPER'S TRUCK, assumed)
    bodies = {
      { name = "body",  mass = "M",  Iy = "Iy", Ix = "Ix", x = "a" },
      { name = "axle1", mass = "m1", Ix = "I1x", x = 0 },
      { name = "axle2", mass = "m2", Ix = "I2x", x = "a + b - d/2" },
      { name = "axle3", mass = "m3", Ix = "I3x", x = "a + b + d/2" },
    },
    links = {
      { name = "1L", upper = "body", lower = "axle1", x = 0, y = "bs1",  k = "K1", c = "C1", mu = "mu1", fd = "fd1", kbs = "Kbs1" },
      { name = "1R", upper = "body", lower = "axle1", x = 0, y = "-bs1", k = "K1", c = "C1", mu = "mu1", fd = "fd1", kbs = "Kbs1" },
      { name = "2L", upper = "body", lower = "axle2", x = "a + b - d/2", y = "bs2",  k = "K2", c = "C2", mu = "mu2", fd = "fd2", kbs = "Kbs2" },
      { name = "2R", upper = "body", lower = "axle2", x = "a + b - d/2", y = "-bs2", k = "K2", c = "C2", mu = "mu2", fd = "fd2", kbs = "Kbs2" },
      { name = "3L", upper = "body", lower = "axle3", x = "a + b + d/2", y = "bs2",  k = "K3", c = "C3", mu = "mu3", fd = "fd3", kbs = "Kbs3" },
      { name = "3R", upper = "body", lower = "axle3", x = "a + b + d/2", y = "-bs2", k = "K3", c = "C3", mu = "mu3", fd = "fd3", kbs = "Kbs3" },
    },
    tyres = {
      { name = "1L", body = "axle1", x = 0, y = "bt1",  k = "KT1", c = "CT1" },
      { name = "1R", body = "axle1", x = 0, y = "-bt1", k = "KT1", c = "CT1" },
      { name = "2L", body = "axle2", x = "a + b - d/2", y = "bt2",  k = "KT2", c = "CT2" },
      { name = "2R", body = "axle2", x = "a + b - d/2", y = "-bt2", k = "KT2", c = "CT2" },
      { name = "3L", body = "axle3", x = "a + b + d/2", y = "bt2",  k = "KT3", c = "CT3" },
      { name = "3R", body = "axle3", x = "a + b + d/2", y = "-bt2", k = "KT3", c = "CT3" },
    },
  },
}
