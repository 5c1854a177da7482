-- options.lua — the option names of the functions that take an options
-- table, for TAB completion in the session: simulate(t, r, {sp<TAB> and
-- road.iso8608{cl<TAB>.  options[name][k] lists the names for the k-th
-- argument as typed (a method's object not counted: road:psd{...} is 1).
-- The session reads this table raw (vrsh.options); tests/test_complete.lua
-- checks every name against the function itself.
return {
  simulate = { [3] = { "speed", "warmup", "duration", "distance", "method", "dt", "rtol", "atol", "out_dt",
    "record", "initial", "cover", "points", "minima" } },
  simulate_batch = { [2] = { "workers", "lanes", "progress", "quiet", "label" } },
  ["road.iso8608"] = { { "class", "Gd0", "w", "length", "dx", "band", "seed", "tracks", "taper", "track_width", "ammon" } },
  ["road.flat"] = { { "length", "dx" } },
  ["road.bump"] = { { "height", "length", "at", "side", "shape", "dx", "total" } },
  ["road.profile"] = { { "x", "left", "right", "h" } },
  ["road.load"] = { [2] = { "units", "xunits", "missing", "sep", "decimal", "columns", "channels", "dx", "reverse", "v",
    "max_step" } },
  ["road:psd"] = { { "track", "method", "segment", "overlap", "window", "bands" } },
  ["road:coherence"] = { { "method", "segment", "overlap", "window", "bands" } },
  ["road:classify"] = { { "band" } },
  ["road:iri"] = { { "segment" } },
  ["road:save"] = { [2] = { "format", "crg" } },
  ["result:psd"] = { [2] = { "segment", "overlap", "window" } },
  ["sweep.run"] = { { "speeds", "truck", "trucks", "labels", "label", "multipliers", "classes", "roads", "seeds", "road",
    "sim", "wheels", "keep", "workers", "quiet", "progress" } },
  ["sweep.safe_speed"] = { { "truck", "class", "road", "seeds", "sim", "limits", "accept", "range", "tol", "scan",
    "known", "workers", "quiet", "progress" } },
  ["sweep.safe_speeds"] = { { "truck", "class", "road", "seeds", "sim", "limits", "accept", "range", "tol", "scan",
    "known", "workers", "quiet", "progress" } },
  ["plot.curves"] = { { "curves", "rows", "x", "y", "by", "yerr", "file", "size", "title", "xlabel", "ylabel", "xrange",
    "yrange", "logx", "logy", "grid", "key", "style", "hlines", "print" } },
  ["plot.series"] = { [3] = { "t0", "t1", "file", "size", "title", "print", "xlabel", "ylabel", "xrange", "yrange" } },
  ["report.table"] = { [3] = { "title", "digits" } },
  ["report.print"] = { [3] = { "title", "digits" } },
  ["report.json"] = { [3] = { "indent" } },
  ["vrsh.pp"] = { [2] = { "depth", "items", "width" } },
}
