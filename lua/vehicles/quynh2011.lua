-- lua/vehicles/quynh2011.lua — the paper's 5-axle tractor-semitrailer (the C
-- parameter table of src/truck.c; vrsh-model(7)).  truck.new("quynh2011") is truck.new().
-- Static axle loads with the defaults (vrsh-model(7), THE PAPER'S TRUCK): 5.23 / 7.64 / 7.64 / 7.68 / 7.68 t,
-- 35.87 t in all.
return {
  name = "quynh2011",
  description = "the paper's 5-axle tractor-semitrailer, 35.9 t, walking-beam tandems on leaf springs",
  source = "Le Van Quynh et al. 2011, J. Southeast Univ. (English Ed.) 27(4), Tab. 1; "
    .. "the values the paper does not print are assumed (vrsh-model(7), THE PAPER'S TRUCK)",
  builtin = true,
  axles = 5,
}
