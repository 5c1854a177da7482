-- figures.lua — the reproduction of Le Van Quynh et al. (2011) behind the
-- paper scenarios (fig5.lua, fig6_7.lua, safe_speed.lua, fig8.lua,
-- kdmin_length.lua, paper.lua; each loads it with
-- require("vrsh.scenario").load "figures.lua"): the runs behind each result of
-- vrsh-model(7), THE PAPER'S RESULTS (all through simulate_batch, sweep.run or
-- sweep.safe_speeds, record = false unless a history is drawn), their tables
-- and plots, and the side-by-side table of the paper's headline numbers
-- (vrsh.paper) beside vrsh's.
local P = require "vrsh.paper"
local S = require "vrsh.scenario"
local report = require "vrsh.report"
local sweep = require "vrsh.sweep"

local M = {}
local fmt = string.format

local function append(list, more) for _, v in ipairs(more) do list[#list + 1] = v end return list end

-- Fig. 5: wheel-force histories --------------------------------------------------

function M.fig5(cfg)
  local f = cfg.fig5
  local t = truck.new()
  local r = road.iso8608 { class = f.class, length = f.length, seed = f.seed }
  local res = simulate_batch({ { truck = t, road = r, speed = f.speed, record = true } },
    { workers = cfg.workers, label = "fig5" })[1]
  local time = res:series("t")
  local cols, series = { "t" }, {}
  for a = 1, 4 do
    for _, s in ipairs { "L", "R" } do
      local n = "F" .. a .. s
      cols[#cols + 1] = n
      series[n] = res:series(n)
    end
  end
  -- the histories of the window, kN
  local hist = { columns = cols }
  for k = 1, #time do
    if time[k] >= f.t0 and time[k] <= f.t1 then
      local row = { t = time[k] }
      for i = 2, #cols do row[cols[i]] = series[cols[i]][k] / 1000 end
      hist[#hist + 1] = row
    end
  end
  -- the header says the units, like fig5.csv's _kN columns: t_s, F1L_kN, ...
  local csv_cols = { { "t", title = "t_s" } }
  for i = 2, #cols do csv_cols[i] = { cols[i], title = cols[i] .. "_kN" } end
  report.csv(hist, cfg.dir .. "/fig5_forces.csv", csv_cols)
  -- statistics of the whole record, from the series (checked against the C metrics)
  local rows = { columns = { "wheel", "Fs_kN", "mean_kN", "min_kN", "max_kN", "dlc", "kdmin", "kdmax", "kdmax_peak" } }
  -- dlc is computed here from the samples; dlc_c is the C metric of the same run
  for a = 1, 4 do
    for si, s in ipairs { "L", "R" } do
      local w = res.wheels[2 * (a - 1) + si]
      local F = series["F" .. a .. s]
      local sum, sq, lo, hi = 0, 0, math.huge, -math.huge
      for k = 1, #F do
        local v = F[k]
        sum = sum + v; sq = sq + (v - w.Fs) ^ 2
        if v < lo then lo = v end
        if v > hi then hi = v end
      end
      rows[#rows + 1] = { wheel = a .. s, Fs_kN = w.Fs / 1000, mean_kN = sum / #F / 1000, min_kN = lo / 1000,
        max_kN = hi / 1000, dlc = math.sqrt(sq / #F) / w.Fs, dlc_c = w.dlc, kdmin = w.kdmin, kdmax = w.kdmax,
        kdmax_peak = w.kdmax_peak }
    end
  end
  S.save(cfg, "fig5", rows, nil, fmt("Fig. 5: wheel forces, ISO level %s (Gd0 %g m^3), %g km/h, %g m road, seed %d "
    .. "(statistics after the %.2f s warm-up; dlc from the record)", f.class, P.Gd0[f.class], f.speed, f.length, f.seed,
    res.warmup))
  local letters = { "a", "b", "c", "d" }
  for a = 1, 4 do
    local Fs = res.wheels[2 * a - 1].Fs / 1000
    local curves = {}
    for _, s in ipairs { "L", "R" } do
      local c = { x = {}, y = {}, title = fmt("wheel %d%s", a, s), style = "lines" }
      for _, h in ipairs(hist) do c.x[#c.x + 1] = h.t; c.y[#c.y + 1] = h["F" .. a .. s] end
      curves[#curves + 1] = c
    end
    S.plot(cfg, "fig5_axle" .. a, { curves = curves, style = "lines", xrange = { f.t0, f.t1 }, yrange = { 0, nil },
      title = fmt("Fig. 5(%s): wheel force on the road, axle %d, ISO level %s, %g km/h", letters[a], a, f.class, f.speed),
      xlabel = "time (s)", ylabel = "vertical wheel force F_T (kN)",
      hlines = { { y = Fs, title = fmt("static load %.1f kN", Fs) },
                 { y = P.limits.kdmin * Fs, title = "kdmin = 0.5 level" } } })
  end
  return { result = res, rows = rows, hist = hist }
end

-- Figs. 6 and 7: factors vs speed, levels A-E ----------------------------------

local function axle_min(row, m, axles)
  local v = math.huge
  for _, a in ipairs(axles) do if row[m .. a] < v then v = row[m .. a] end end
  return v
end

-- derived columns: max(0, 1 - 1.9*dlc) per axle (what the paper's kdmin values
-- fit, vrsh-model(7), THE PAPER'S RESULTS; 0 <= kdmin as in its Eq. 9), worst of axles 2 and 3
local function derive(row)
  local worst = math.huge
  for a = 1, 5 do
    row["kdfit" .. a] = math.max(0, 1 - 1.9 * row["dlc" .. a])
    if row["kdfit" .. a] < worst then worst = row["kdfit" .. a] end
  end
  row.kdfit = worst
  row.kdmin23 = axle_min(row, "kdmin", { 2, 3 })
  row.kdfit23 = axle_min(row, "kdfit", { 2, 3 })
end

-- the grid of speeds x levels (geometric means and lower bounds), one batch
function M.kd_speed(cfg, levels, lower)
  levels, lower = levels or cfg.classes, lower or cfg.lower
  local classes, info = {}, {}
  for _, c in ipairs(levels) do classes[#classes + 1] = P.class_spec(c, "mean"); info[c] = { c, "mean" } end
  for _, c in ipairs(lower) do
    classes[#classes + 1] = P.class_spec(c, "lower"); info[c .. " lower"] = { c, "lower" }
  end
  local rows = sweep.run { classes = classes, speeds = cfg.speeds, seeds = cfg.seeds, road = { length = cfg.length },
                           workers = cfg.workers }
  for _, r in ipairs(rows) do
    r.level, r.bound = info[r.class][1], info[r.class][2]
    r.Gd0 = P.Gd0[r.level] * (r.bound == "lower" and 0.5 or 1)
    derive(r)
  end
  rows.columns = { "class", "Gd0", "speed", "seeds", "dlc", "kdmin", "kdmin_sd", "kdmin_axle", "kdmin23", "kdfit",
    "kd_p05", "kdmax", "kdmax_axle", "kdmax_peak", "nu", "liftoff", "bumpstop" }
  return rows
end

function M.row_at(rows, class, speed)
  for _, r in ipairs(rows) do if r.class == class and r.speed == speed then return r end end
end

local function paper_point(x, y, title) return { x = { x }, y = { y }, title = title, style = "points" } end

function M.fig6_7(cfg, rows)
  local note = fmt("%g m records, mean of %d seed%s", cfg.length, cfg.seeds, cfg.seeds > 1 and "s" or "")
  S.save(cfg, "kd_speed", rows, nil,
    fmt("Figs. 6-7: factors vs speed (worst axle; kdmin23 = worst of axles 2-3; kdfit = 1 - 1.9*dlc), %s", note))
  note = fmt("(%g m, %d seed%s)", cfg.length, cfg.seeds, cfg.seeds > 1 and "s" or "")   -- for plot titles
  local function mean_only(r) return r.bound == "mean" and ("level " .. r.level) or nil end
  local function cde(r)
    if r.level == "C" or r.level == "D" or r.level == "E" then
      return fmt("level %s, Gd0 %s", r.level, r.bound == "lower" and "lower bound" or "geometric mean")
    end
  end
  local sx = { xlabel = "speed (km/h)", xrange = { cfg.speeds[1] - 5, cfg.speeds[#cfg.speeds] + 5 } }
  local function opts(t)
    for k, v in pairs(sx) do t[k] = t[k] or v end
    return t
  end
  local pk = {
    paper_point(72, P.paper.kdmin_C72, "paper: C, 72 km/h"), paper_point(72, P.paper.kdmin_D72, "paper: D, 72 km/h") }
  local pK = {
    paper_point(72, P.paper.kdmax_C72, "paper: C, 72 km/h"), paper_point(72, P.paper.kdmax_D72, "paper: D, 72 km/h") }
  local lim_kdmin = { { y = 0.5, title = "kdmin = 0.5 (maintenance)" }, { y = 0, title = "kdmin = 0 (repair)" } }
  local lim_kdmax = { { y = 1.5, title = "kdmax = 1.5 (durability)" } }
  S.plot(cfg, "fig6_kdmin", opts { curves = append(S.curves(rows, "speed", "kdmin", mean_only, "kdmin_sd"), pk),
    title = "Fig. 6: kdmin = min F/F_S, worst axle, Gd0 = class mean " .. note,
    ylabel = "kdmin (-)", hlines = lim_kdmin, yrange = { -0.05, 1 } })
  S.plot(cfg, "fig6_kdmin_bounds", opts { curves = append(S.curves(rows, "speed", "kdmin", cde, "kdmin_sd"), pk),
    title = "Fig. 6, levels C-E: kdmin, Gd0 = class mean and lower bound " .. note,
    ylabel = "kdmin (-)", hlines = lim_kdmin, yrange = { -0.05, 1 } })
  S.plot(cfg, "fig6_kdmin_fit", opts { curves = append(S.curves(rows, "speed", "kdfit", cde), pk),
    title = "Fig. 6 as the paper's values fit: 1 - 1.9 DLC, worst axle " .. note,
    ylabel = "max(0, 1 - 1.9 DLC) (-)", hlines = lim_kdmin, yrange = { -0.05, 1 } })
  S.plot(cfg, "fig7_kdmax", opts { curves = append(S.curves(rows, "speed", "kdmax", mean_only, "kdmax_sd"), pK),
    title = "Fig. 7: kdmax = 1 + 1.64 DLC (Eq. 11), worst axle, Gd0 = class mean " .. note,
    ylabel = "kdmax (-)", hlines = lim_kdmax })
  S.plot(cfg, "fig7_kdmax_bounds", opts { curves = append(S.curves(rows, "speed", "kdmax", cde, "kdmax_sd"), pK),
    title = "Fig. 7, levels C-E: kdmax (Eq. 11), Gd0 = class mean and lower bound " .. note,
    ylabel = "kdmax (-)", hlines = lim_kdmax })
  S.plot(cfg, "fig7_kdmax_peak", opts { curves = S.curves(rows, "speed", "kdmax_peak", mean_only, "kdmax_peak_sd"),
    title = "Fig. 7, peak form: max F/F_S (Eq. 10), worst axle, Gd0 = class mean " .. note,
    ylabel = "kdmax peak (-)", hlines = lim_kdmax })
end

-- Safe speeds ------------------------------------------------------------------

-- the two readings of the kdmin limit, as safe-speed searches: kdmin as the
-- minimum of the record (limits), or as 1 - 1.9*DLC (the paper's values fit
-- it; accept, so that the limit is the paper's formula exactly)
local function fit_holds(row)
  for a = 1, row.axles do
    local k = math.max(0, 1 - 1.9 * row["dlc" .. a])
    if k < P.limits.kdmin then return false, fmt("1-1.9DLC %.3f < 0.5 on axle %d", k, a) end
  end
  return true
end
M.criteria = {
  { name = "kdmin", text = "kdmin = min F/F_S >= 0.5 and kdmax <= 1.5 (vrsh-model(7), ASSESSMENT FACTORS)",
    search = { limits = { kdmin = P.limits.kdmin, kdmax = P.limits.kdmax } } },
  { name = "fit", text = "1 - 1.9*DLC >= 0.5 and kdmax <= 1.5 (the paper's kdmin, vrsh-model(7), THE PAPER'S RESULTS)",
    search = { limits = { kdmax = P.limits.kdmax }, accept = fit_holds } },
}

-- M.safe_speeds(cfg, rows, levels): for every level x bound x criterion, the
-- highest speed below which the criterion holds: the grid cfg.speeds first
-- (its runs are those of rows), then bisection to 1 km/h below the lowest
-- grid speed that breaks it (sweep.safe_speeds: the searches step together,
-- one batch per step)
function M.safe_speeds(cfg, rows, levels)
  local searches = { scan = cfg.speeds, seeds = cfg.seeds, road = { length = cfg.length }, known = rows,
                     workers = cfg.workers }
  local meta = {}
  for _, level in ipairs(levels) do
    for _, bound in ipairs { "mean", "lower" } do
      for _, crit in ipairs(M.criteria) do
        local s = { class = P.class_spec(level, bound) }
        for k, v in pairs(crit.search) do s[k] = v end
        searches[#searches + 1] = s
        meta[#searches] = { level = level, bound = bound, crit = crit }
      end
    end
  end
  local infos = sweep.safe_speeds(searches)
  local out = { columns = { "class", "Gd0", "criterion", "safe_speed", "paper", "limited_by" } }
  for i, info in ipairs(infos) do
    local m = meta[i]
    local why = info.limited_by or ""
    if info.speed and not info.fails_at then why = "holds up to the top of the range"
    elseif info.speed then why = fmt("%s at %g km/h", why, info.fails_at) end
    if info.holds_again then why = fmt("%s; holds again at %g km/h", why, info.holds_again) end
    out[#out + 1] = { class = info.class, level = m.level, bound = m.bound,
      Gd0 = P.Gd0[m.level] * (m.bound == "lower" and 0.5 or 1), criterion = m.crit.name, safe_speed = info.speed,
      safe_text = info.speed and fmt("%d", info.speed) or fmt("< %d", cfg.speeds[1]),
      paper = P.paper.safe[m.level], limited_by = why, holds_again = info.holds_again }
  end
  return out
end

function M.save_safe(cfg, safe)
  local cols = { "class", "Gd0", "criterion", { "safe_text", title = "safe speed (km/h)" },
    { "paper", title = "paper (km/h)" }, "limited_by" }
  local lines = {}
  for _, c in ipairs(M.criteria) do lines[#lines + 1] = fmt("  %-5s %s", c.name, c.text) end
  return S.save(cfg, "safe_speed", safe, cols,
    fmt("Safe speeds (the highest speed below which the criterion holds at every speed), %g m records, mean of %d "
      .. "seeds, 1 km/h resolution; criteria:\n%s", cfg.length, cfg.seeds,
      table.concat(lines, "\n")), nil,
    { "class", "level", "bound", "Gd0", "criterion", "safe_speed", "safe_text", "paper", "limited_by", "holds_again" })
end

-- Fig. 8: nu vs stiffness multipliers ------------------------------------------

function M.fig8(cfg)
  local f = cfg.fig8
  local rows = sweep.run { multipliers = { KT = f.mult, K = f.mult }, classes = f.classes, speeds = { f.speed },
                           seeds = cfg.seeds, road = { length = cfg.length }, workers = cfg.workers }
  for _, r in ipairs(rows) do r.nu23 = math.max(r.nu2, r.nu3) end
  rows.columns = { "family", "multiplier", "class", "speed", "dlc", "nu", "nu_sd", "nu_axle", "nu23" }
  local cross = { columns = { "family", "class", "crossing", "paper", "nu_max", "at" } }
  for _, fam in ipairs { "KT", "K" } do
    for _, c in ipairs(f.classes) do
      local best, at, first = -math.huge, nil, nil
      for _, r in ipairs(rows) do
        if r.family == fam and r.class == c then
          if r.nu > best then best, at = r.nu, r.multiplier end
          if r.multiplier == f.mult[1] then first = r.nu end
        end
      end
      -- the multiplier above which nu > 1.56: where nu first rises through it;
      -- above it from the first multiplier on: below the range
      local x = sweep.crossing(rows, "multiplier", "nu", P.limits.nu, { family = fam, class = c }, "up")
      local text = x and fmt("%.2f", x) or (first >= P.limits.nu and fmt("< %g", f.mult[1])) or "none"
      cross[#cross + 1] = { family = fam, class = c, crossing = x, crossing_text = text,
        paper = c == "B" and (fam == "KT" and P.paper.nu_KT or P.paper.nu_K) or nil, nu_max = best, at = at }
    end
  end
  local note = fmt("%g km/h, %g m records, mean of %d seeds", f.speed, cfg.length, cfg.seeds)
  S.save(cfg, "fig8", rows, nil, "Fig. 8: load-stress factor nu (worst axle; nu23 = worst of axles 2-3) vs multiplier, "
    .. note)
  S.save(cfg, "fig8_crossing", cross, { "family", "class", { "crossing_text", title = "nu > 1.56 above" },
    "paper", "nu_max", { "at", title = "at multiplier" } },
    "Fig. 8: the multiplier above which nu > 1.56 (where nu first rises through 1.56, linear interpolation; none: not crossed in the range)")
  for _, fam in ipairs { "KT", "K" } do
    local curves = S.curves(rows, "multiplier", "nu", function(r)
      return r.family == fam and ("level " .. r.class .. ", worst axle") or nil end, "nu_sd")
    curves[#curves + 1] = paper_point(fam == "KT" and P.paper.nu_KT or P.paper.nu_K, P.limits.nu,
      "paper: crossing on level B")
    S.plot(cfg, "fig8_" .. fam, { curves = curves, hlines = { { y = P.limits.nu, title = "nu = 1.56 (road-friendly)" } },
      title = fmt("Fig. 8: nu vs %s multiplier (%s), %g km/h (%g m, %d seeds)", fam,
        fam == "KT" and "tyre stiffness KT1..KT5" or "suspension stiffness K1..K3", f.speed, cfg.length, cfg.seeds),
      xlabel = fmt("%s multiplier (x paper value)", fam), ylabel = "nu = 1 + 6 DLC^2 + 3 DLC^4 (-)" })
  end
  return rows, cross
end

-- kdmin vs record length ---------------------------------------------------------

-- One run per (level, seed) of cfg.rec.length m plus the warm-up, without a
-- record: its samples' minima of F_a/F_Sa (axles 2 and 3) over blocks of the
-- shortest window are gathered during the run (simulate option 'minima'; a
-- record of every sample and a pass over it cost twice the run); windows of L m
-- (multiples of the first L) are unions of blocks, and kdmin is averaged over
-- the windows and seeds.  The separate roads run in the same batch.
function M.kdmin_length(cfg)
  local f = cfg.rec
  local t = truck.new()
  local d5 = t:distances()[5]
  local v = f.speed / 3.6
  local warm = d5 / v + 2
  local len = f.length + v * warm + 1
  local acc = {}       -- acc[level][L] = {sum23 =, n =}
  local dlc = {}       -- dlc[level] = sum over seeds of max(dlc2, dlc3)
  local full = {}      -- the C metrics' kdmin of the whole record (seed sum)
  local wmin = {}      -- the same from the samples here
  local jobs = {}
  for _, c in ipairs(f.classes) do
    acc[c], dlc[c], full[c], wmin[c] = {}, 0, 0, 0
    for seed = 1, f.seeds do jobs[#jobs + 1] = { level = c, seed = seed, spec = P.class_spec(c:sub(1, 1),
      c:find("lower") and "lower" or "mean") } end
  end
  -- the block: the shortest window in samples (out_dt 1 ms); checked below
  -- against the samples per metre of each run
  local block = math.max(1, math.floor(f.windows[1] / (v * 0.001) + 0.5))
  local batch = {}
  for k, j in ipairs(jobs) do
    local rd = road.iso8608 { class = j.spec.class, Gd0 = j.spec.Gd0, length = len, seed = j.seed }
    batch[k] = { truck = t, road = rd, speed = f.speed, record = false, minima = { axles = { 2, 3 }, block = block } }
  end
  -- separate runs on roads whose record is L m (windows from f.roads[1] to
  -- f.roads[2] m; a road as long as the long record would repeat it), record =
  -- false: kdmin as a user gets it from simulate
  local sep = {}
  local warm_m = v * warm
  for _, c in ipairs(f.classes) do
    local spec = P.class_spec(c:sub(1, 1), c:find("lower") and "lower" or "mean")
    for _, Lw in ipairs(f.windows) do
      if Lw >= f.roads[1] and Lw <= f.roads[2] then
        for seed = 1, f.seeds do
          batch[#batch + 1] = { truck = t, speed = f.speed, record = false,
            road = road.iso8608 { class = spec.class, Gd0 = spec.Gd0, length = Lw + warm_m, seed = seed } }
          sep[#batch - #jobs] = { c = c, L = Lw }
        end
      end
    end
  end
  local res = simulate_batch(batch, { workers = cfg.workers, label = "record length" })
  for i, j in ipairs(jobs) do
    local r, c = res[i], j.level
    -- (F_aL + F_aR) / Fs_a of axles 2 and 3, the smaller of the two: its
    -- minimum over the whole record (tail included) and over blocks of the
    -- shortest window
    local n = r.samples
    local per_m = n / (f.speed / 3.6 * (r.t_last - r.t_first))   -- samples per metre
    local bw = math.max(1, math.floor(f.windows[1] * per_m + 0.5))
    if bw ~= block then
      error(string.format("kdmin_length: the %g m window is %d samples of this run, not the %d gathered", f.windows[1],
        bw, block), 0)
    end
    local whole, blocks = r.minima.whole, r.minima.blocks
    wmin[c] = wmin[c] + whole
    for _, Lw in ipairs(f.windows) do
      local nb = math.floor(Lw / f.windows[1] + 0.5)
      local nw = #blocks // nb
      if nw >= 1 then
        local e = acc[c][Lw] or { sum = 0, n = 0 }
        acc[c][Lw] = e
        for k = 0, nw - 1 do
          local m = math.huge
          for b = k * nb + 1, (k + 1) * nb do if blocks[b] < m then m = blocks[b] end end
          e.sum, e.n = e.sum + m, e.n + 1
        end
      end
    end
    dlc[c] = dlc[c] + math.max(r.axles[2].dlc, r.axles[3].dlc)
    full[c] = full[c] + math.min(r.axles[2].kdmin, r.axles[3].kdmin)
  end
  local road_min = {}
  for i = 1, #sep do
    local r = res[#jobs + i]
    local key = sep[i].c .. "@" .. sep[i].L
    road_min[key] = (road_min[key] or 0) + math.min(r.axles[2].kdmin, r.axles[3].kdmin) / f.seeds
  end
  local rows = { columns = { "class", "length_m", "seconds", "windows", "kdmin23", "kdmin_road", "fit", "paper" } }
  for _, c in ipairs(f.classes) do
    local fit = math.max(0, 1 - 1.9 * dlc[c] / f.seeds)
    for _, Lw in ipairs(f.windows) do
      local e = acc[c][Lw]
      if e then
        rows[#rows + 1] = { class = c, length_m = Lw, seconds = Lw / v, windows = e.n, kdmin23 = e.sum / e.n,
          fit = fit, paper = P.paper["kdmin_" .. c:sub(1, 1) .. "72"],
          record_kdmin = full[c] / f.seeds, record_min = wmin[c] / f.seeds, kdmin_road = road_min[c .. "@" .. Lw] }
      end
    end
  end
  S.save(cfg, "kdmin_length", rows, nil, fmt("kdmin (worst of axles 2-3, mean over windows of the record and %d seeds) "
    .. "vs record length, %g km/h;\nkdmin_road = the same from separate runs on roads of length_m + %.1f m (the warm-up); "
    .. "fit = 1 - 1.9*DLC of the whole record", f.seeds, f.speed, warm_m))
  -- one picture of all levels, then one per level with its checks beside it
  local base = { logx = true, xrange = { f.windows[1] / 1.3, f.windows[#f.windows] * 1.3 }, yrange = { -0.02, 0.8 },
    xlabel = fmt("record length (m of road; 20 m = 1 s at %g km/h)", f.speed), ylabel = "kdmin = min F/F_S (-)" }
  local function with(t) for k, val in pairs(base) do if t[k] == nil then t[k] = val end end return t end
  local function paper_line(level)
    local p = P.paper["kdmin_" .. level .. "72"]
    return { x = { f.windows[1], f.windows[#f.windows] }, y = { p, p }, title = fmt("paper, level %s: %.2f", level, p),
      style = "lines" }
  end
  local curves = S.curves(rows, "length_m", "kdmin23", function(r) return "level " .. r.class end)
  for _, level in ipairs { "C", "D" } do curves[#curves + 1] = paper_line(level) end
  S.plot(cfg, "kdmin_length", with { curves = curves,
    title = fmt("kdmin falls as the record grows: %g km/h, worst of axles 2-3, %d seeds", f.speed, f.seeds) })
  for _, c in ipairs(f.classes) do
    local function mine(r) return r.class == c end
    local cs = S.curves(rows, "length_m", "kdmin23", function(r) return mine(r) and "windows of one long record" end)
    local sepc = S.curves(rows, "length_m", "kdmin_road", function(r)
      return mine(r) and r.kdmin_road and "separate roads of that record length" or nil end)
    for _, x in ipairs(sepc) do x.style = "points"; cs[#cs + 1] = x end
    local fitc = S.curves(rows, "length_m", "fit", function(r) return mine(r) and "1 - 1.9 DLC of the record" end)
    for _, x in ipairs(fitc) do x.style = "lines"; cs[#cs + 1] = x end
    cs[#cs + 1] = paper_line(c:sub(1, 1))
    S.plot(cfg, "kdmin_length_" .. c:gsub(" ", "_"), with { curves = cs,
      title = fmt("kdmin vs record length, level %s (Gd0 %g m^3), %g km/h, axles 2-3, %d seeds", c,
        P.Gd0[c:sub(1, 1)] * (c:find("lower") and 0.5 or 1), f.speed, f.seeds) })
  end
  return rows
end

-- The side-by-side table ---------------------------------------------------------

-- M.compare{grid =, safe =, cross =} -> rows: each headline number of vrsh-model(7), THE PAPER'S RESULTS
-- beside vrsh's value for the class geometric mean and its lower bound
function M.compare(cfg, o)
  local out = { columns = { "result", "paper", "mean", "d_mean", "lower", "d_lower", "closer" } }
  local function add(name, paper, vm, vl, digits)
    local d = digits or "%.3f"
    local below = fmt("< %d", cfg.speeds[1])   -- a safe speed below the range
    local tm, tl = vm == false and below or nil, vl == false and below or nil
    if vm == false then vm = nil end
    if vl == false then vl = nil end
    local r = { result = name, paper = paper, mean = vm, lower = vl,
      d_mean = vm and paper and vm - paper or nil, d_lower = vl and paper and vl - paper or nil }
    if r.d_mean and r.d_lower then
      r.closer = math.abs(r.d_mean) < math.abs(r.d_lower) and "mean" or
        (math.abs(r.d_mean) > math.abs(r.d_lower) and "lower" or "both")
    end
    r.fmt, r.mean_text, r.lower_text = d, tm, tl
    out[#out + 1] = r
  end
  if o.grid then
    local g = o.grid
    local function at(label, m) local r = M.row_at(g, label, 72); return r and r[m] end
    local rec = fmt("%g m", cfg.length)
    add("kdmin C 72 km/h, ax 2-3 (min of " .. rec .. ")", P.paper.kdmin_C72, at("C", "kdmin23"), at("C lower", "kdmin23"))
    add("kdmin C 72 km/h, ax 2-3 (1-1.9 DLC)", P.paper.kdmin_C72, at("C", "kdfit23"), at("C lower", "kdfit23"))
    add("kdmin D 72 km/h, ax 2-3 (min of " .. rec .. ")", P.paper.kdmin_D72, at("D", "kdmin23"), at("D lower", "kdmin23"))
    add("kdmin D 72 km/h, ax 2-3 (1-1.9 DLC)", P.paper.kdmin_D72, at("D", "kdfit23"), at("D lower", "kdfit23"))
    add("kdmax C 72 km/h (Eq. 11, worst axle)", P.paper.kdmax_C72, at("C", "kdmax"), at("C lower", "kdmax"))
    add("kdmax D 72 km/h (Eq. 11, worst axle)", P.paper.kdmax_D72, at("D", "kdmax"), at("D lower", "kdmax"))
  end
  if o.safe then
    for _, level in ipairs { "C", "D", "E" } do
      for _, crit in ipairs(M.criteria) do
        local vm, vl
        for _, s in ipairs(o.safe) do
          if s.level == level and s.criterion == crit.name then
            if s.bound == "mean" then vm = s.safe_speed or false else vl = s.safe_speed or false end
          end
        end
        if vm ~= nil or vl ~= nil then
          add(fmt("safe speed %s, km/h (%s)", level, crit.name == "fit" and "1-1.9 DLC" or "kdmin of " .. cfg.length
            .. " m"), P.paper.safe[level], vm, vl, "%d")
        end
      end
    end
  end
  if o.cross then
    for _, fam in ipairs { "KT", "K" } do
      for _, c in ipairs(o.cross) do
        if c.family == fam and (c.class == "B" or c.class == "C") then
          add(fmt("nu > 1.56 above %s x (level %s%s)", fam, c.class, c.class == "B" and ", 72 km/h" or "; paper: B"),
            fam == "KT" and P.paper.nu_KT or P.paper.nu_K, c.crossing, nil, "%.2f")
        end
      end
    end
  end
  return out
end

-- the table as text: numbers in each row's own format, "none" for no value
function M.compare_text(rows, title)
  local cols = { "result", "paper", "mean", "d_mean", "lower", "d_lower", "closer" }
  local show = {}
  for i, r in ipairs(rows) do
    local s = { result = r.result, closer = r.closer or "" }
    for _, k in ipairs { "paper", "mean", "d_mean", "lower", "d_lower" } do
      local v = r[k]
      if v == nil then s[k] = r[k .. "_text"] or (k == "mean" and "none") or "-"
      elseif r.fmt == "%d" and math.type(v) ~= "float" then s[k] = fmt("%d", v)
      else s[k] = fmt(r.fmt, v) end
    end
    show[i] = s
  end
  return report.table(show, { { "result", title = "result (vrsh-model(7), THE PAPER'S RESULTS)" }, "paper",
    { "mean", title = "vrsh Gd0 mean" }, { "d_mean", title = "diff" }, { "lower", title = "vrsh Gd0 lower" },
    { "d_lower", title = "diff" }, "closer" }, { title = title })
end

function M.assumed_text()
  local p = truck.new():params()
  local lines, line = { "Assumed parameters (vrsh-model(7), THE PAPER'S TRUCK: the paper does not print them; SI units):" }, " "
  for _, n in ipairs(P.assumed) do
    local s = fmt("%s = %g", n, p[n])
    if #line + #s + 2 > 78 then lines[#lines + 1] = line .. ","; line = " " end
    line = line .. (line == " " and " " or ", ") .. s
  end
  lines[#lines + 1] = line
  return table.concat(lines, "\n")
end

return M
