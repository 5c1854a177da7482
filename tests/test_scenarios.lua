-- test_scenarios.lua — every scenario of scenarios/ in its quick form (short
-- roads, two speeds, few seeds): the files it writes, and its numbers against
-- expectations computed another way — the static loads of vrsh-model(7), THE PAPER'S TRUCK, the
-- C metrics against the samples, the ISO 8608 amplitude scaling (one class up
-- doubles the profile, the lower bound divides it by sqrt 2), the safe speeds
-- against sweep.safe_speed and direct re-runs, nested record windows.
-- The scenarios run in this process (their return values are the tables);
-- paper.lua also runs as a command, as `make demo` runs it.
local paper = require "vrsh.paper"
local figures = dofile("scenarios/figures.lua")
local VRSH = os.getenv("VRSH") or "./vrsh"

local function readall(p) local f = io.open(p, "rb"); if not f then return nil end local s = f:read("a"); f:close(); return s end
-- a fresh directory, removed after the test that made it (harness.lua removes files only)
local made = {}
local function tmpdir()
  local d = tmpname(".d"); assert(os.execute('mkdir -p "' .. d .. '"'))
  made[#made + 1] = d
  return d
end
local test0 = test
local function test(name, fn)   -- luacheck: ignore (shadows the harness's test)
  test0(name, function()
    local ok, err = xpcall(fn, debug.traceback)
    for _, d in ipairs(made) do os.execute('rm -rf "' .. d .. '"') end
    made = {}
    if not ok then error(err, 0) end
  end)
end
local function is_png(p) local s = readall(p); return s ~= nil and s:sub(1, 8) == "\137PNG\r\n\26\n" end

-- run scenarios/NAME.lua in this process with arg = {dir, "--quick"}; its
-- printed tables are kept, not shown
local function scenario(name, dir)
  local chunk = assert(loadfile("scenarios/" .. name .. ".lua"))
  local saved_arg, saved_print, out = arg, print, {}
  arg = { [0] = "scenarios/" .. name .. ".lua", dir, "--quick" }
  print = function(...) local t = table.pack(...) for i = 1, t.n do out[#out + 1] = tostring(t[i]) end end
  local ok, a, b = pcall(chunk)
  arg, print = saved_arg, saved_print
  if not ok then error(a, 0) end
  return a, b, table.concat(out, "\n")
end

-- a CSV file as a list of records keyed by the header (RFC 4180 quotes)
local function read_csv(p)
  local s = assert(readall(p), "missing " .. p)
  local rows, header, rec, field, i, inq = {}, nil, {}, {}, 1, false
  local function endfield() rec[#rec + 1] = table.concat(field); field = {} end
  local function endrec()
    endfield()
    if not header then header = rec
    else
      local r = {}
      for k, h in ipairs(header) do r[h] = tonumber(rec[k]) or rec[k] end
      rows[#rows + 1] = r
    end
    rec = {}
  end
  while i <= #s do
    local c = s:sub(i, i)
    if inq then
      if c == '"' then
        if s:sub(i + 1, i + 1) == '"' then field[#field + 1] = '"'; i = i + 1 else inq = false end
      else field[#field + 1] = c end
    elseif c == '"' then inq = true
    elseif c == "," then endfield()
    elseif c == "\r" then -- CRLF
    elseif c == "\n" then endrec()
    else field[#field + 1] = c end
    i = i + 1
  end
  if #field > 0 or #rec > 0 then endrec() end
  return rows, header
end

local function files(dir, names)
  for _, n in ipairs(names) do
    local p = dir .. "/" .. n
    if n:match("%.png$") then check(is_png(p), "%s is not a PNG", p)
    else check(readall(p) and #readall(p) > 0, "%s missing or empty", p) end
  end
end

test("paper helpers: options, the assumed parameters", function()
  fails("unknown option '%-%-qick'", paper.options, { "--qick" }, "x")
  fails("x: option %-%-seeds must be an integer >= 1 %(got '2.5'%)", paper.options, { "--seeds=2.5" }, "x")
  fails("option %-%-length must be a number >= 100 %(got 'ten'%)", paper.options, { "--length=ten" }, "x")
  fails("more than one output directory", paper.options, { "a", "b" }, "x")
  local d = tmpdir() .. "/a/b"
  local cfg = paper.options({ d, "--quick", "--seeds=3" })
  check(cfg.dir == d and cfg.quick and cfg.seeds == 3 and cfg.length == 150 and cfg.workers == nil, "options parsed")
  check(os.execute('[ -d "' .. d .. '" ]'), "output directory created")
  -- the defaults are copied: a scenario that changes its cfg leaves the next one's alone
  cfg.fig5.speed = 1
  check(paper.options({ d, "--quick" }).fig5.speed == 72, "nested defaults copied")
  check(paper.options({ d, "--workers=3" }).workers == 3 and paper.options({ d }).length == 500, "full form, workers")
  check(figures.assumed_text():find("Kk = 1e%+07") and figures.assumed_text():find("vmu = 0.01"), "assumed list")
  -- paper.* keeps the scenario helpers' old names: the same functions
  local scenario = require "vrsh.scenario"
  for _, k in ipairs { "save", "plot", "wait", "curves", "now", "mkdir", "number_option", "plotted" } do
    check(paper[k] == scenario[k], "paper.%s is scenario.%s", k, k)
  end
end)

test("scenario.load finds a file beside the running script", function()
  local d = tmpdir()
  local f = assert(io.open(d .. "/helper.lua", "w"))
  f:write("return {answer = 42}\n")
  f:close()
  local saved = arg
  arg = { [0] = d .. "/main.lua" }
  local ok, m = pcall(require("vrsh.scenario").load, "helper.lua")
  arg = saved
  check(ok and m.answer == 42, "load: %s", tostring(m))
end)

test("scenario.parse: the numeric options of a spec, and the usage made from them", function()
  local S = require "vrsh.scenario"
  local d = tmpdir()
  local spec = { full = { n = 3, x = 1.5 }, quick = { n = 1, x = 1.5 }, quick_help = "tiny",
    numbers = { { "n", integer = true, min = 2, help = "count" }, { "x", min = 0.5, arg = "X", help = "a ratio" } } }
  local cfg = S.parse("demo", { d, "--n=5" }, spec)
  check(cfg.n == 5 and cfg.x == 1.5 and cfg.name == "demo" and not cfg.quick and cfg.dir == d, "parsed")
  check(S.parse("demo", { d, "--quick", "--x=0.75" }, spec).n == 1, "quick defaults")
  fails("demo: option %-%-n must be an integer >= 2 %(got '1'%)", S.parse, "demo", { d, "--n=1" }, spec)
  fails("demo: option %-%-x must be a number >= 0.5 %(got '0.25'%)", S.parse, "demo", { d, "--x=0.25" }, spec)
  local u = S.usage("demo", spec)
  check(u == "usage: vrsh scenarios/demo.lua [DIR] [--quick] [--n=N] [--x=X] [--workers=N]\n" ..
    "  DIR         output directory (default results/demo)\n  --quick     tiny\n  --n=N       count (default 3)\n" ..
    "  --x=X       a ratio (default 1.5)\n  --workers=N worker threads (default: every core)", "usage:\n%s", u)
  -- the older form: numbers by name and a usage text of its own
  local old = { full = { n = 3 }, quick = { n = 1 }, usage = "use me", numbers = { n = { integer = true, min = 1 } } }
  check(S.parse("demo", { d, "--quick", "--n=4" }, old).n == 4 and S.usage("demo", old) == "use me", "older spec form")
  fails("demo: unknown option '%-%-x=2'\nuse me", S.parse, "demo", { d, "--x=2" }, old)
end)

test("fig5: histories written, statistics agree with vrsh-model(7), THE PAPER'S TRUCK and the C metrics", function()
  local d = tmpdir()
  local out = scenario("fig5", d)
  files(d, { "fig5.txt", "fig5.csv", "fig5.json", "fig5_forces.csv", "fig5_axle1.png", "fig5_axle2.png",
             "fig5_axle3.png", "fig5_axle4.png" })
  -- static wheel loads from the axle loads of vrsh-model(7), THE PAPER'S TRUCK (5.23, 7.64, 7.64, 7.68 t)
  local axle_t = { 5.23, 7.64, 7.64, 7.68 }
  check(#out.rows == 8, "8 wheels (got %d)", #out.rows)
  for _, r in ipairs(out.rows) do
    local a = tonumber(r.wheel:sub(1, 1))
    near(r.Fs_kN, axle_t[a] * 9.81 / 2, 0.002, 0, "Fs of " .. r.wheel)
    near(r.mean_kN, r.Fs_kN, 0.05, 0, "mean force of " .. r.wheel)    -- dynamic loads average out
    near(r.dlc, r.dlc_c, 1e-9, 0, "dlc from the samples vs the C metric, " .. r.wheel)
    near(r.min_kN / r.Fs_kN, r.kdmin, 1e-9, 0, "kdmin from the samples, " .. r.wheel)
    check(r.dlc > 0.03 and r.dlc < 0.6, "level C dlc of %s plausible (%g)", r.wheel, r.dlc)
  end
  local rows, header = read_csv(d .. "/fig5_forces.csv")
  check(table.concat(header, ",") == "t_s,F1L_kN,F1R_kN,F2L_kN,F2R_kN,F3L_kN,F3R_kN,F4L_kN,F4R_kN", "header %s",
        table.concat(header, ","))
  near(rows[1].t_s, 3, 0, 1e-9, "window start")
  near(rows[#rows].t_s, 5, 0, 1e-9, "window end")
  -- the values are in kN, as the header says: they average near the static
  -- load of each wheel (vrsh-model(7), THE PAPER'S TRUCK)
  for a = 1, 4 do
    for _, s in ipairs { "L", "R" } do
      local sum = 0
      for _, r in ipairs(rows) do sum = sum + r["F" .. a .. s .. "_kN"] end
      near(sum / #rows, axle_t[a] * 9.81 / 2, 0.1, 0, "mean of F" .. a .. s .. "_kN over the window")
    end
  end
  check(math.abs(#rows - 2001) <= 1, "1 ms samples over 2 s (%d)", #rows)
end)

local grid   -- fig6_7's rows, reused below
test("fig6_7: files; factors scale with the ISO 8608 amplitude", function()
  local d = tmpdir()
  grid = scenario("fig6_7", d)
  files(d, { "kd_speed.txt", "kd_speed.csv", "kd_speed.json", "fig6_kdmin.png", "fig6_kdmin_bounds.png",
             "fig6_kdmin_fit.png", "fig7_kdmax.png", "fig7_kdmax_bounds.png", "fig7_kdmax_peak.png" })
  check(#grid == 8 * 2, "8 classes x 2 speeds (got %d rows)", #grid)
  check(#read_csv(d .. "/kd_speed.csv") == #grid, "CSV has every row")
  for _, v in ipairs { 30, 72 } do
    -- the same seed gives the same phases: one class up doubles the profile, so in
    -- the (nearly linear) regime without lift-off the DLC doubles on the tandem
    -- axles; the front axle's leaf-spring friction (a larger share of its load)
    -- keeps it further from linear ...
    for _, pair in ipairs { { "A", "B" }, { "B", "C" } } do
      local lo, hi = figures.row_at(grid, pair[1], v), figures.row_at(grid, pair[2], v)
      for a = 2, 5 do
        local ratio = hi["dlc" .. a] / lo["dlc" .. a]
        check(ratio > 1.75 and ratio < 2.25, "dlc%d %s/%s at %d km/h = %.3f, expected about 2", a, pair[2], pair[1], v, ratio)
      end
    end
    -- ... and the lower bound of the class (Gd0 / 2) divides it by sqrt 2
    local m, l = figures.row_at(grid, "C", v), figures.row_at(grid, "C lower", v)
    for a = 1, 5 do near(l["dlc" .. a] / m["dlc" .. a], 1 / math.sqrt(2), a == 1 and 0.1 or 0.04, 0, "C lower/mean dlc" .. a) end
    for _, r in ipairs(grid) do
      if r.speed == v then
        for a = 1, 5 do
          check(r["kdmin" .. a] <= r["kd_p05_" .. a] and r["kd_p05_" .. a] < 1 and r["kd_p95_" .. a] > 1
                and r["kd_p95_" .. a] <= r["kdmax_peak" .. a] + 1e-12,
                "%s %d km/h axle %d: kdmin <= p05 < 1 < p95 <= peak", r.class, v, a)
        end
      end
    end
    -- rougher roads, lower kdmin (worst axle): A > C > E
    local kA, kC, kE = figures.row_at(grid, "A", v).kdmin, figures.row_at(grid, "C", v).kdmin, figures.row_at(grid, "E", v).kdmin
    check(kA > kC and kC >= kE, "kdmin A %.3f > C %.3f >= E %.3f at %d km/h", kA, kC, kE, v)
  end
end)

test("safe_speed: each speed agrees with sweep.safe_speed, holds at v and fails at v + 1", function()
  local d = tmpdir()
  local safe = scenario("safe_speed", d)
  files(d, { "safe_speed.txt", "safe_speed.csv", "safe_speed.json" })
  check(#safe == 12, "3 levels x 2 bounds x 2 criteria (got %d)", #safe)
  local cfg = paper.options({ d, "--quick" })
  -- the two criteria as plain limits (1 - 1.9 DLC >= 0.5 is DLC <= 0.5 / 1.9)
  local limits = { kdmin = { kdmin = 0.5, kdmax = 1.5 }, fit = { dlc = 0.5 / 1.9, kdmax = 1.5 } }
  local function holds(r, crit)
    for a = 1, 5 do
      if r["kdmax" .. a] > 1.5 then return false end
      if crit == "kdmin" and r["kdmin" .. a] < 0.5 then return false end
      if crit == "fit" and 1 - 1.9 * r["dlc" .. a] < 0.5 then return false end
    end
    return true
  end
  local checked = 0
  for _, s in ipairs(safe) do
    if s.level ~= "E" then
      local v = sweep.safe_speed { class = paper.class_spec(s.level, s.bound), road = { length = cfg.length },
        seeds = cfg.seeds, limits = limits[s.criterion], range = { cfg.speeds[1], cfg.speeds[#cfg.speeds] },
        scan = cfg.speeds[#cfg.speeds] - cfg.speeds[1], quiet = true }
      check(v == s.safe_speed, "%s %s: the scenario %s, sweep.safe_speed %s", s.class, s.criterion,
        tostring(s.safe_speed), tostring(v))
      if s.safe_speed and s.safe_speed < cfg.speeds[#cfg.speeds] then
        local rows = sweep.run { classes = { paper.class_spec(s.level, s.bound) }, speeds = { s.safe_speed, s.safe_speed + 1 },
          seeds = cfg.seeds, road = { length = cfg.length }, quiet = true }
        check(holds(rows[1], s.criterion), "%s %s holds at %d", s.class, s.criterion, s.safe_speed)
        check(not holds(rows[2], s.criterion), "%s %s fails at %d", s.class, s.criterion, s.safe_speed + 1)
        check(s.limited_by:find(" at " .. (s.safe_speed + 1) .. " km/h", 1, true), "%s %s: limited_by %s", s.class, s.criterion,
          s.limited_by)
        checked = checked + 1
      end
    end
  end
  check(checked >= 2, "at least two safe speeds inside the range were re-run (%d)", checked)
end)

test("fig8: nu vs multipliers; multiplier 1 is the plain truck of fig6_7", function()
  local d = tmpdir()
  local rows, cross = scenario("fig8", d)
  files(d, { "fig8.txt", "fig8.csv", "fig8.json", "fig8_crossing.csv", "fig8_KT.png", "fig8_K.png" })
  check(#rows == 2 * 3 and #cross == 2, "rows %d, crossings %d", #rows, #cross)
  local byfam = {}
  for _, r in ipairs(rows) do
    byfam[r.family] = byfam[r.family] or {}
    byfam[r.family][r.multiplier] = r
  end
  -- softer tyres carry lower dynamic loads (Cebon): nu(KT x 0.5) < nu(KT x 2.5)
  check(byfam.KT[0.5].nu < byfam.KT[2.5].nu, "nu KT x0.5 %.3f < x2.5 %.3f", byfam.KT[0.5].nu, byfam.KT[2.5].nu)
  for _, c in ipairs(cross) do
    if c.crossing then check(c.crossing >= 0.5 and c.crossing <= 2.5 and c.nu_max > 1.56, "crossing in range")
    else check(c.nu_max <= 1.56, "no crossing means nu stays below 1.56 (max %g)", c.nu_max) end
  end
  -- the run at KT x 2.5 equals a direct sweep of truck:scale{KT = 2.5}
  local cfg = paper.options({ d, "--quick" })
  local direct = sweep.run { truck = truck.new():scale { KT = 2.5 }, classes = { "B" }, speeds = { 72 },
                             seeds = cfg.seeds, road = { length = cfg.length }, quiet = true }[1]
  near(byfam.KT[2.5].dlc2, direct.dlc2, 1e-12, 0, "dlc2 KT x2.5")
  -- multiplier 1 of either family is the plain truck: fig6_7's level B row at 72 km/h
  if grid then
    local b = figures.row_at(grid, "B", 72)
    for _, fam in ipairs { "KT", "K" } do
      for a = 1, 5 do near(byfam[fam][1]["dlc" .. a], b["dlc" .. a], 1e-12, 0, fam .. " x1 dlc" .. a) end
    end
    check(math.abs(byfam.K[2.5].dlc2 - b.dlc2) > 1e-6, "K x2.5 differs from the plain truck")
  end
end)

test("kdmin_length: minima fall as the record grows; the whole record's minimum is the C metric", function()
  local d = tmpdir()
  local rows = scenario("kdmin_length", d)
  files(d, { "kdmin_length.txt", "kdmin_length.csv", "kdmin_length.json", "kdmin_length.png", "kdmin_length_C.png" })
  check(#rows == 3, "3 window lengths (got %d)", #rows)
  for i = 2, #rows do
    check(rows[i].kdmin23 <= rows[i - 1].kdmin23 + 1e-12, "kdmin %g m %.4f <= %g m %.4f", rows[i].length_m,
      rows[i].kdmin23, rows[i - 1].length_m, rows[i - 1].kdmin23)
  end
  near(rows[1].record_min, rows[1].record_kdmin, 1e-9, 0, "whole-record minimum vs result kdmin")
  check(rows[#rows].kdmin23 >= rows[1].record_min - 1e-12, "a window's minimum is not below the record's")
  check(rows[1].windows == 4 * rows[2].windows or rows[1].windows >= 4 * rows[2].windows,
    "25 m windows %d, 100 m windows %d", rows[1].windows, rows[2].windows)
  -- kdmin_road: a separate run whose record (road minus the warm-up d5 + 2 s * v) is 100 m
  check(rows[1].kdmin_road == nil and rows[2].kdmin_road, "separate roads from 100 m on")
  local t = truck.new()
  local v = 72 / 3.6
  local warm = t:distances()[5] + 2 * v
  local res = simulate(t, road.iso8608 { class = "C", length = 100 + warm, seed = 1 }, { speed = 72, record = false })
  near(res.t_last - res.t_first, 100 / v, 0, 1.5e-3, "record of the separate road")
  near(rows[2].kdmin_road, math.min(res.axles[2].kdmin, res.axles[3].kdmin), 1e-12, 0, "kdmin_road 100 m")
end)

test("paper.lua as a command: the side-by-side table against the paper's results", function()
  local d = tmpdir()
  local rc = os.execute(VRSH .. ' -q scenarios/paper.lua "' .. d .. '" --quick >"' .. d .. '/stdout" 2>"' .. d .. '/stderr"')
  check(rc == true, "exit status (stderr: %s)", readall(d .. "/stderr") or "")
  files(d, { "paper.txt", "paper.csv", "paper.json", "fig5_axle1.png", "fig6_kdmin.png", "fig7_kdmax.png",
             "fig8_KT.png", "kdmin_length.png", "safe_speed.csv" })
  local want = { ["kdmin C"] = 0.55, ["kdmin D"] = 0.22, ["kdmax C"] = 1.39, ["kdmax D"] = 1.68,
    ["safe speed C"] = 70, ["safe speed D"] = 55, ["safe speed E"] = 30, ["nu > 1.56 above KT "] = 1.93,
    ["nu > 1.56 above K "] = 2.2 }
  local rows = read_csv(d .. "/paper.csv")
  check(#rows == 14, "14 comparison rows (got %d)", #rows)
  for _, r in ipairs(rows) do
    local hit
    for k, v in pairs(want) do if r.result:sub(1, #k) == k then hit = v end end
    check(hit and r.paper == hit, "row '%s': paper value %s", r.result, tostring(r.paper))
    if type(r.mean) == "number" then near(r.d_mean, r.mean - r.paper, 1e-9, 1e-12, "d_mean of " .. r.result) end
  end
  local txt = readall(d .. "/paper.txt")
  check(txt:find("Assumed parameters", 1, true) and txt:find("Wall time", 1, true), "notes in paper.txt")
  check(readall(d .. "/stdout"):find("The paper (vrsh-model(7), THE PAPER'S RESULTS) beside vrsh", 1, true), "table printed")
  -- a usage error: status 2, the message and the usage on stderr, no traceback
  local ok, how, code = os.execute(VRSH .. ' -q scenarios/fig5.lua "' .. d .. '" --qick 2>"' .. d .. '/err2"')
  local err = readall(d .. "/err2")
  check(not ok and how == "exit" and code == 2, "exit status 2 (%s %s)", tostring(how), tostring(code))
  check(err:find("fig5: unknown option '%-%-qick'") and err:find("usage: vrsh scenarios/fig5.lua [DIR] [--quick] [--seeds=N] [--length=M] [--workers=N]", 1, true) and not err:find("traceback"),
    "stderr: %s", err)
end)

test("without gnuplot a scenario still writes its tables and says why the plots are missing", function()
  local plot = require "vrsh.plot"
  local d = tmpdir()
  local saved_prog, saved_err = plot.gnuplot, io.stderr
  local said = {}
  plot.gnuplot = d .. "/no-such-gnuplot"
  io.stderr = { write = function(_, ...) for _, s in ipairs { ... } do said[#said + 1] = tostring(s) end end }
  local ok, err = pcall(scenario, "fig8", d)
  plot.gnuplot, io.stderr = saved_prog, saved_err
  check(ok, "scenario failed: %s", tostring(err))
  files(d, { "fig8.txt", "fig8.csv", "fig8_crossing.json" })
  check(readall(d .. "/fig8_KT.png") == nil, "no plot file without gnuplot")
  local msg = table.concat(said)
  check(msg:find("no plot fig8_KT.png", 1, true) and msg:find("gnuplot not found", 1, true), "message: %s", msg)
end)

test("scenario.plot draws in the background: files after scenario.wait, and after a failure before it", function()
  local scenario = require "vrsh.scenario"
  local d = tmpdir()
  local cfg = { dir = d, formats = { "png", "svg" }, name = "bg" }
  local n0 = #scenario.plotted
  check(scenario.plot(cfg, "a", { curves = { { x = { 1, 2, 3 }, y = { 1, 4, 9 } } } }), "started")
  check(scenario.wait() == 0 and #scenario.plotted == n0 + 2 and is_png(d .. "/a.png"), "drawn and listed after wait")
  -- a script that fails after starting two plots (one of them failing): at
  -- exit the good one is in place, the bad one reported, no temporaries
  local script = d .. "/fails.lua"
  local f = assert(io.open(script, "w"))
  f:write(string.format([[
local S = require "vrsh.scenario"
local cfg = { dir = %q, formats = { "png", "svg" }, name = "bg" }
S.plot(cfg, "good", { curves = { { x = { 1, 2, 3 }, y = { 1, 4, 9 } } } })
S.plot(cfg, "bad", { curves = { { x = { 1, 2 }, y = { 0 / 0, 0 / 0 } } } })
error("fails before scenario.wait")
]], d))
  f:close()
  local ok = os.execute(VRSH .. ' -q "' .. script .. '" 2>"' .. d .. '/err"')
  local err = readall(d .. "/err")
  check(not ok and err:find("fails before scenario.wait", 1, true) and err:find("bg: no plot bad.png, bad.svg", 1, true),
    "stderr: %s", err)
  local p = io.popen('ls -A "' .. d .. '"')
  local names = p:read("a"); p:close()
  check(is_png(d .. "/good.png") and readall(d .. "/good.svg") and not names:find("tmp") and not names:find("bad"),
    "files: %s", names)
end)
