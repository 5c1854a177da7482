-- lua/vehicles/tractor6.lua — a 6-axle tractor-semitrailer at 40 t gross: a
-- 6x4 tractor (steer axle on leaf springs with friction; a drive tandem of two
-- independent axles on air springs) and a semitrailer on a tridem of three
-- independent axles on air springs (no Coulomb friction, dampers, bump stops;
-- wide-base single tyres), joined by a fifth wheel (the link pair kL/kR of
-- vrsh-model(7), THE PAPER'S TRUCK).  Tractor and trailer each rest on more supports than
-- equilibrium fixes: the statics are indeterminate and the loads are those the
-- stiffnesses share (a tandem and a tridem without load-sharing linkage).
-- Sources: the steer-spring friction, the tractor's tyres and the fifth wheel
-- are the paper's truck's (Le Van Quynh et al. 2011, Tab. 1, and its assumed
-- values, vrsh-model(7), THE PAPER'S TRUCK); the gross weight and axle loads are held to Council
-- Directive 96/53/EC (5- or 6-axle articulated vehicle 40 t; tridem 1.3-1.4 m
-- apart 24 t; tandem of a motor vehicle 1.3-1.8 m apart 19 t with twin tyres
-- and air suspension; single non-driving axle 10 t); the air suspensions, the
-- trailer's tyres and all masses and lengths are representative (not from a
-- named source).  Undamped modes of the linearised model: bodies 0.95-1.79 Hz,
-- axles 6.6-14.9 Hz.
-- Static loads with the defaults (g = 9.81, stiffness-shared; K u = f):
--   axle 1: 6.37 t (62.5 kN); drive tandem 2: 6.97 t (68.3 kN), 3: 6.67 t (65.5 kN);
--   tridem 4: 6.57 t (64.4 kN), 5: 6.66 t (65.4 kN), 6: 6.76 t (66.3 kN);
--   tandem 13.64 t, tridem 19.99 t, fifth wheel 10.86 t; 40.00 t in all.
-- Linearised at rest (friction as the damper mu*S/vmu): the fastest mode has
-- |lambda| = 466 1/s, so RK4 at dt = 1 ms has |lambda| dt = 0.47 (its limit is
-- about 2.8; the paper's truck: 1567 1/s, 1.57).
return {
  name = "tractor6",
  description = "6-axle tractor-semitrailer, 40 t gross: 6x4 tractor (leaf steer axle, air-sprung drive tandem), "
    .. "semitrailer on an air-sprung tridem",
  source = "the steer-spring friction, tractor tyres and fifth wheel after Le Van Quynh et al. 2011 (Tab. 1, vrsh-model(7)), "
    .. "the rest representative, axle loads within Council Directive 96/53/EC",
  params = {
    -- name,  default,   unit,     meaning,                                         source[, rule]
    -- tractor
    { "M1",   6000,      "kg",     "tractor sprung mass",                           "representative (tractor about 9.15 t)" },
    { "Icy",  2.5e4,     "kg m^2", "tractor pitch inertia",                         "representative (cf. the paper's assumed 2.0e4 for 4.9 t)" },
    { "Icx",  3.5e3,     "kg m^2", "tractor roll inertia",                          "representative (cf. the paper's assumed 3.0e3)" },
    { "mA1",  750,       "kg",     "steer axle with wheels and brakes",             "representative" },
    { "I1x",  420,       "kg m^2", "steer axle roll inertia",                       "representative" },
    { "mA2",  1200,      "kg",     "first drive axle with dual wheels",             "representative" },
    { "mA3",  1200,      "kg",     "second drive axle with dual wheels",            "representative" },
    { "I2x",  700,       "kg m^2", "first drive axle roll inertia",                 "representative" },
    { "I3x",  700,       "kg m^2", "second drive axle roll inertia",                "representative" },
    { "a1",   1.30,      "m",      "steer axle to tractor CG",                      "representative" },
    { "L2",   3.90,      "m",      "steer axle to the drive tandem centre",         "representative" },
    { "l3",   0.675,     "m",      "tandem centre to either drive axle (half the 1.35 m spread)", "representative" },
    { "xk",   3.30,      "m",      "steer axle to the fifth wheel (kingpin)",       "representative (0.6 m ahead of the tandem centre)" },
    { "b1",   0.50,      "m",      "half-spacing of the steer-axle springs",        "representative" },
    { "b2",   0.60,      "m",      "half-spacing of the drive-axle air springs",    "representative" },
    { "bt1",  1.02,      "m",      "half-track of the steer tyres",                 "representative (2.04 m track)" },
    { "bt2",  0.92,      "m",      "half-track of the drive dual-tyre centres",     "representative (1.84 m)" },
    { "K1",   3.0e5,     "N/m",    "steer leaf-spring stiffness per side",          "representative (stiffer than the paper's K1, for a level tractor)" },
    { "C1",   1.2e4,     "N s/m",  "steer damping per side",                        "representative (about 0.2 of critical)", ">=0" },
    { "mu1",  0.05,      "-",      "steer leaf-spring friction coefficient",        "Le Van Quynh et al. 2011, Tab. 1 (mu1)", ">=0" },
    { "fd1",  0.08,      "m",      "steer jounce clearance before the bump stop",   "representative (the paper's truck's assumed fd1, vrsh-model(7))" },
    { "Kbs1", 3.0e6,     "N/m",    "steer bump-stop stiffness per side",            "representative (10 x K1, as vrsh-model(7) assumes for the paper's truck)", ">=0" },
    { "K2",   3.0e5,     "N/m",    "air-spring stiffness per side, axle 2",         "representative" },
    { "C2",   2.4e4,     "N s/m",  "damping per side, axle 2",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "mu2",  0,         "-",      "friction coefficient, axle 2",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd2",  0.07,      "m",      "jounce clearance before the bump stop, axle 2", "representative" },
    { "Kbs2", 3.0e6,     "N/m",    "bump-stop stiffness per side, axle 2",          "representative (10 x K2)", ">=0" },
    { "K3",   3.0e5,     "N/m",    "air-spring stiffness per side, axle 3",         "representative" },
    { "C3",   2.4e4,     "N s/m",  "damping per side, axle 3",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "mu3",  0,         "-",      "friction coefficient, axle 3",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd3",  0.07,      "m",      "jounce clearance before the bump stop, axle 3", "representative" },
    { "Kbs3", 3.0e6,     "N/m",    "bump-stop stiffness per side, axle 3",          "representative (10 x K3)", ">=0" },
    { "KT1",  8.9665e5,  "N/m",    "steer tyre stiffness per side (single tyre)",   "Le Van Quynh et al. 2011, Tab. 1 (KT1)" },
    { "CT1",  1.105e3,   "N s/m",  "steer tyre damping per side",                   "Le Van Quynh et al. 2011, Tab. 1 (CT1)", ">=0" },
    { "KT2",  1.7933e6,  "N/m",    "axle 2 tyre stiffness per side (dual pair)",    "Le Van Quynh et al. 2011, Tab. 1 (KT2)" },
    { "CT2",  2.414e3,   "N s/m",  "axle 2 tyre damping per side",                  "Le Van Quynh et al. 2011, Tab. 1 (CT2)", ">=0" },
    { "KT3",  1.7933e6,  "N/m",    "axle 3 tyre stiffness per side (dual pair)",    "Le Van Quynh et al. 2011, Tab. 1 (KT3)" },
    { "CT3",  2.414e3,   "N s/m",  "axle 3 tyre damping per side",                  "Le Van Quynh et al. 2011, Tab. 1 (CT3)", ">=0" },
    -- fifth wheel
    { "Kk",   1.0e7,     "N/m",    "fifth-wheel vertical stiffness per side",       "representative (the paper's truck's assumed Kk, vrsh-model(7))" },
    { "Ck",   5.0e4,     "N s/m",  "fifth-wheel damping per side",                  "representative (the paper's truck's assumed Ck, vrsh-model(7))", ">=0" },
    { "bk",   0.5,       "m",      "fifth-wheel half-width",                        "representative (the paper's truck's assumed bk, vrsh-model(7))" },
    -- semitrailer
    { "M2",   28750,     "kg",     "semitrailer sprung mass (with payload)",        "representative (40 t gross, the 96/53/EC limit)" },
    { "Isy",  4.5e5,     "kg m^2", "semitrailer pitch inertia",                     "representative (cf. the paper's assumed 4.0e5 for 27.5 t)" },
    { "Isx",  3.0e4,     "kg m^2", "semitrailer roll inertia",                      "representative (the paper's assumed Isx, vrsh-model(7))" },
    { "mA4",  700,       "kg",     "trailer axle 4 with wheels and brakes",         "representative" },
    { "mA5",  700,       "kg",     "trailer axle 5 with wheels and brakes",         "representative" },
    { "mA6",  700,       "kg",     "trailer axle 6 with wheels and brakes",         "representative" },
    { "I4x",  350,       "kg m^2", "trailer axle 4 roll inertia",                   "representative" },
    { "I5x",  350,       "kg m^2", "trailer axle 5 roll inertia",                   "representative" },
    { "I6x",  350,       "kg m^2", "trailer axle 6 roll inertia",                   "representative" },
    { "e",    4.80,      "m",      "kingpin to semitrailer CG",                     "representative (payload spread over a 13.6 m deck)" },
    { "Lt",   7.70,      "m",      "kingpin to the tridem centre",                  "representative" },
    { "dt",   1.31,      "m",      "tridem axle spacing",                           "representative (within 96/53/EC's 1.3-1.4 m tridem class)" },
    { "b3",   0.65,      "m",      "half-spacing of the trailer air springs",       "representative" },
    { "bt3",  1.00,      "m",      "half-track of the trailer tyres",               "representative (2.0 m track)" },
    { "K4",   3.0e5,     "N/m",    "air-spring stiffness per side, axle 4",         "representative" },
    { "K5",   3.0e5,     "N/m",    "air-spring stiffness per side, axle 5",         "representative" },
    { "K6",   3.0e5,     "N/m",    "air-spring stiffness per side, axle 6",         "representative" },
    { "C4",   2.4e4,     "N s/m",  "damping per side, axle 4",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "C5",   2.4e4,     "N s/m",  "damping per side, axle 5",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "C6",   2.4e4,     "N s/m",  "damping per side, axle 6",                      "representative (the bounce of its group damped at about 0.25 of critical, as a road-friendly air suspension must be: Directive 96/53/EC, Annex II, D > 0.20)", ">=0" },
    { "mu4",  0,         "-",      "friction coefficient, axle 4",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "mu5",  0,         "-",      "friction coefficient, axle 5",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "mu6",  0,         "-",      "friction coefficient, axle 6",                  "representative (air springs: no interleaf friction; the small friction of the bushings is left out)", ">=0" },
    { "fd4",  0.07,      "m",      "jounce clearance before the bump stop, axle 4", "representative" },
    { "fd5",  0.07,      "m",      "jounce clearance before the bump stop, axle 5", "representative" },
    { "fd6",  0.07,      "m",      "jounce clearance before the bump stop, axle 6", "representative" },
    { "Kbs4", 3.0e6,     "N/m",    "bump-stop stiffness per side, axle 4",          "representative (10 x K4)", ">=0" },
    { "Kbs5", 3.0e6,     "N/m",    "bump-stop stiffness per side, axle 5",          "representative (10 x K5)", ">=0" },
    { "Kbs6", 3.0e6,     "N/m",    "bump-stop stiffness per side, axle 6",          "representative (10 x K6)", ">=0" },
    { "KT4",  1.0e6,     "N/m",    "axle 4 tyre stiffness per side (wide-base single)", "representative" },
    { "KT5",  1.0e6,     "N/m",    "axle 5 tyre stiffness per side (wide-base single)", "representative" },
    { "KT6",  1.0e6,     "N/m",    "axle 6 tyre stiffness per side (wide-base single)", "representative" },
    { "CT4",  1.2e3,     "N s/m",  "axle 4 tyre damping per side",                  "representative (cf. the paper's CT1)", ">=0" },
    { "CT5",  1.2e3,     "N s/m",  "axle 5 tyre damping per side",                  "representative (cf. the paper's CT1)", ">=0" },
    { "CT6",  1.2e3,     "N s/m",  "axle 6 tyre damping per side",                  "representative (cf. the paper's CT1)", ">=0" },
  },
  families = {
    M = { "M1", "M2", "Icy", "Icx", "Isy", "Isx" },
    m = { "mA1", "mA2", "mA3", "mA4", "mA5", "mA6", "I1x", "I2x", "I3x", "I4x", "I5x", "I6x" },
    K = { "K1", "K2", "K3", "K4", "K5", "K6" }, C = { "C1", "C2", "C3", "C4", "C5", "C6" },
    mu = { "mu1", "mu2", "mu3", "mu4", "mu5", "mu6" }, fd = { "fd1", "fd2", "fd3", "fd4", "fd5", "fd6" },
    Kbs = { "Kbs1", "Kbs2", "Kbs3", "Kbs4", "Kbs5", "Kbs6" },
    KT = { "KT1", "KT2", "KT3", "KT4", "KT5", "KT6" }, CT = { "CT1", "CT2", "CT3", "CT4", "CT5", "CT6" },
  },
  vehicle = {
    g = 9.81, vmu = 0.01,              -- vmu: the paper's truck's (vrsh-model(7), THE PAPER'S TRUCK, assumed)
    bodies = {
      { name = "tractor", mass = "M1",  Iy = "Icy", Ix = "Icx", x = "a1" },
      { name = "trailer", mass = "M2",  Iy = "Isy", Ix = "Isx", x = "xk + e" },
      { name = "axle1",   mass = "mA1", Ix = "I1x", x = 0 },
      { name = "axle2",   mass = "mA2", Ix = "I2x", x = "L2 - l3" },
      { name = "axle3",   mass = "mA3", Ix = "I3x", x = "L2 + l3" },
      { name = "axle4",   mass = "mA4", Ix = "I4x", x = "xk + Lt - dt" },
      { name = "axle5",   mass = "mA5", Ix = "I5x", x = "xk + Lt" },
      { name = "axle6",   mass = "mA6", Ix = "I6x", x = "xk + Lt + dt" },
    },
    links = {
      { name = "1L", upper = "tractor", lower = "axle1", x = 0, y = "b1",  k = "K1", c = "C1", mu = "mu1", fd = "fd1", kbs = "Kbs1" },
      { name = "1R", upper = "tractor", lower = "axle1", x = 0, y = "-b1", k = "K1", c = "C1", mu = "mu1", fd = "fd1", kbs = "Kbs1" },
      { name = "2L", upper = "tractor", lower = "axle2", x = "L2 - l3", y = "b2",  k = "K2", c = "C2", mu = "mu2", fd = "fd2", kbs = "Kbs2" },
      { name = "2R", upper = "tractor", lower = "axle2", x = "L2 - l3", y = "-b2", k = "K2", c = "C2", mu = "mu2", fd = "fd2", kbs = "Kbs2" },
      { name = "3L", upper = "tractor", lower = "axle3", x = "L2 + l3", y = "b2",  k = "K3", c = "C3", mu = "mu3", fd = "fd3", kbs = "Kbs3" },
      { name = "3R", upper = "tractor", lower = "axle3", x = "L2 + l3", y = "-b2", k = "K3", c = "C3", mu = "mu3", fd = "fd3", kbs = "Kbs3" },
      { name = "4L", upper = "trailer", lower = "axle4", x = "xk + Lt - dt", y = "b3",  k = "K4", c = "C4", mu = "mu4", fd = "fd4", kbs = "Kbs4" },
      { name = "4R", upper = "trailer", lower = "axle4", x = "xk + Lt - dt", y = "-b3", k = "K4", c = "C4", mu = "mu4", fd = "fd4", kbs = "Kbs4" },
      { name = "5L", upper = "trailer", lower = "axle5", x = "xk + Lt", y = "b3",  k = "K5", c = "C5", mu = "mu5", fd = "fd5", kbs = "Kbs5" },
      { name = "5R", upper = "trailer", lower = "axle5", x = "xk + Lt", y = "-b3", k = "K5", c = "C5", mu = "mu5", fd = "fd5", kbs = "Kbs5" },
      { name = "6L", upper = "trailer", lower = "axle6", x = "xk + Lt + dt", y = "b3",  k = "K6", c = "C6", mu = "mu6", fd = "fd6", kbs = "Kbs6" },
      { name = "6R", upper = "trailer", lower = "axle6", x = "xk + Lt + dt", y = "-b3", k = "K6", c = "C6", mu = "mu6", fd = "fd6", kbs = "Kbs6" },
      { name = "kL", upper = "trailer", lower = "tractor", x = "xk", y = "bk",  k = "Kk", c = "Ck" },
      { name = "kR", upper = "trailer", lower = "tractor", x = "xk", y = "-bk", k = "Kk", c = "Ck" },
    },
    tyres = {
      { name = "1L", body = "axle1",  x = 0, y = "bt1",  k = "KT1", c = "CT1" },
      { name = "1R", body = "axle1",  x = 0, y = "-bt1", k = "KT1", c = "CT1" },
      { name = "2L", body = "axle2",  x = "L2 - l3", y = "bt2",  k = "KT2", c = "CT2" },
      { name = "2R", body = "axle2",  x = "L2 - l3", y = "-bt2", k = "KT2", c = "CT2" },
      { name = "3L", body = "axle3",  x = "L2 + l3", y = "bt2",  k = "KT3", c = "CT3" },
      { name = "3R", body = "axle3",  x = "L2 + l3", y = "-bt2", k = "KT3", c = "CT3" },
      { name = "4L", body = "axle4",  x = "xk + Lt - dt", y = "bt3",  k = "KT4", c = "CT4" },
      { name = "4R", body = "axle4",  x = "xk + Lt - dt", y = "-bt3", k = "KT4", c = "CT4" },
      { name = "5L", body = "axle5",  x = "xk + Lt", y = "bt3",  k = "KT5", c = "CT5" },
      { name = "5R", body = "axle5",  x = "xk + Lt", y = "-bt3", k = "KT5", c = "CT5" },
      { name = "6L", body = "axle6",  x = "xk + Lt + dt", y = "bt3",  k = "KT6", c = "CT6" },
      { name = "6R", body = "axle6",  x = "xk + Lt + dt", y = "-bt3", k = "KT6", c = "CT6" },
    },
  },
}
