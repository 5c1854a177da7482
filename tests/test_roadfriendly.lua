-- test_roadfriendly.lua — the road-friendly suspension test (Directive
-- 96/53/EC, Annex II) on models whose answer is known: the quarter truck's
-- bounce against its linear modes, the verdict at the limits, friction's
-- amplitude-dependent damping, and the three methods against each other.

-- a quarter truck whose body mode has damping ratio zeta (friction off)
local function quarter(over)
  local t = truck.new("quarter", over)
  return t, t:modes()[1]
end

test("the quarter truck: frequency and damping recovered to 1% by every method", function()
  local t, m = quarter { mu = 0 }
  for _, method in ipairs { "pulldown", "drop", "step" } do
    local r = t:roadfriendly { method = method }
    check(r.group[1] == 1 and #r.group == 1, "%s: group %s", method, table.concat(r.group, "+"))
    near(r.frequency, m.fd, 0.01, 0, method .. ": bounce frequency = the damped body mode")
    near(r.damping, m.zeta, 0.01, 0, method .. ": exact damping ratio = the body mode's zeta")
    -- the regulation's form ln(A1/A2) / 2 pi is the exact form stretched by 1/sqrt(1 - zeta^2)
    local c1 = r.cycles[1]
    near(c1.zeta_logdec, c1.zeta / math.sqrt(1 - c1.zeta ^ 2), 1e-9, 0, method .. ": the two forms")
    near(r.damping_logdec, r.damping, 0.01, 0, method .. ": the forms differ by about zeta^2 / 2")
    check(math.abs(r.damping_no_dampers or 0) < 0.02, "%s: no dampers, no friction: no damping (%s)", method,
      tostring(r.damping_no_dampers))
    check(#r.peaks >= 4 and #r.transient.t == #r.transient.d, "%s: transient and peaks", method)
  end
end)

test("the verdict flips where zeta crosses 0.20 and f crosses 2.0 Hz", function()
  local base = truck.new("quarter", { mu = 0 }):params()
  -- damping: C scaled so the body mode's zeta is 0.19, then 0.21
  local function with_zeta(z)
    local lo, hi = 0, 20
    for _ = 1, 50 do
      local mid = 0.5 * (lo + hi)
      local _, m = quarter { mu = 0, C = base.C * mid }
      if m.zeta < z then lo = mid else hi = mid end
    end
    return quarter { mu = 0, C = base.C * 0.5 * (lo + hi) }
  end
  local t19, t21 = with_zeta(0.19), with_zeta(0.21)
  local r19, r21 = t19:roadfriendly {}, t21:roadfriendly {}
  check(not r19.passes and not r19.checks[2].ok, "zeta 0.19 must fail the damping check (D = %.4f)", r19.damping)
  check(r21.passes and r21.checks[2].ok, "zeta 0.21 must pass (D = %.4f, f = %.3f)", r21.damping, r21.frequency)
  -- frequency: K scaled (damping kept near 0.25) so the bounce is at 1.97 and at 2.03 Hz
  local function with_f(f)
    local lo, hi = 0.2, 5
    for _ = 1, 50 do
      local mid = 0.5 * (lo + hi)
      local _, m = quarter { mu = 0, K = base.K * mid, C = base.C * 2.6 * math.sqrt(mid) }
      if m.fd < f then lo = mid else hi = mid end
    end
    local k = 0.5 * (lo + hi)
    return quarter { mu = 0, K = base.K * k, C = base.C * 2.6 * math.sqrt(k) }
  end
  local rlo, rhi = with_f(1.97):roadfriendly {}, with_f(2.03):roadfriendly {}
  check(rlo.checks[1].ok and rlo.passes, "1.97 Hz must pass (f = %.4f, D = %.3f)", rlo.frequency, rlo.damping)
  check(not rhi.checks[1].ok and not rhi.passes, "2.03 Hz must fail (f = %.4f)", rhi.frequency)
  check(tostring(r21):find("VERDICT: road-friendly", 1, true) and tostring(r19):find("FAIL", 1, true),
    "print shows the certificate")
end)

test("friction only: the damping depends on the amplitude and counts without dampers", function()
  local t = truck.new("quarter", { mu = 0.08, C = 0 })
  local r = t:roadfriendly { method = "drop" }
  check(#r.cycles >= 3, "%d cycles", #r.cycles)
  -- Coulomb friction takes a fixed amplitude per cycle: the ratio grows as the bounce dies
  check(r.cycles[3].zeta > 1.2 * r.cycles[1].zeta, "zeta per cycle %.4f .. %.4f", r.cycles[1].zeta, r.cycles[3].zeta)
  -- C = 0 already: removing the dampers changes nothing, friction stays
  near(r.damping_no_dampers, r.damping, 1e-9, 0, "no dampers = the same friction")
  check(not r.checks[3].ok and not r.checks[4].ok, "friction alone fails the no-damper and damper checks")
  -- with dampers and friction, the no-damper run keeps the friction
  local rf = truck.new("quarter", { mu = 0.08 }):roadfriendly { method = "drop" }
  local r0 = truck.new("quarter", { mu = 0 }):roadfriendly { method = "drop" }
  check(rf.damping_no_dampers > 0.02 and math.abs(r0.damping_no_dampers) < 0.01,
    "friction damps without dampers: %.4f (without friction %.4f)", rf.damping_no_dampers, r0.damping_no_dampers)
end)

test("the three methods agree within 5% on a linear vehicle, and with its modes", function()
  local t = truck.new("tractor6", { mu1 = 0 })
  local r = {}
  for _, m in ipairs { "step", "pulldown", "drop" } do r[m] = t:roadfriendly { method = m } end
  check(table.concat(r.drop.group, "+") == "4+5+6", "the heaviest group behind the front axle: %s",
    table.concat(r.drop.group, "+"))
  for _, m in ipairs { "step", "pulldown" } do
    near(r[m].frequency, r.drop.frequency, 0.05, 0, m .. " vs drop: frequency")
    near(r[m].damping, r.drop.damping, 0.05, 0, m .. " vs drop: damping")
  end
  near(r.drop.frequency, r.drop.modal.fd, 0.02, 0, "the linear model's bounce")
  near(r.drop.damping, r.drop.modal.zeta, 0.05, 0, "the linear model's damping")
  check(r.drop.passes, "tractor6's air-sprung tridem is road-friendly")
end)

test("t:roadfriendly: options and errors", function()
  local t = truck.new()
  fails("truck:roadfriendly: unknown option 'methd'", t.roadfriendly, t, { methd = "drop" })
  fails("truck:roadfriendly: option 'method' must be \"step\", \"pulldown\" or \"drop\"", t.roadfriendly, t, { method = "shake" })
  fails("truck:roadfriendly: option 'group': the vehicle has no axle 9", t.roadfriendly, t, { group = { 9 } })
  fails("truck:roadfriendly: option 'footprint' must be a length", t.roadfriendly, t, { method = "step", footprint = -1 })
  local r = t:roadfriendly { group = { 2, 3 } }
  check(r.chassis == "tractor" and #r.group == 2, "the drive group under the tractor")
  local png = os.tmpname() .. ".png"
  check(plot.roadfriendly(r, { file = png }) == png, "plot.roadfriendly writes the file")
  os.remove(png)
  fails("plot.roadfriendly: argument 1 must be the result of t:roadfriendly", plot.roadfriendly, {})
end)

test("scenarios/roadfriendly.lua --quick: certificates, the air variant tuned, the conclusion", function()
  local d = os.tmpname(); os.remove(d)
  local p = io.popen((os.getenv("VRSH") or "./vrsh") .. ' -q scenarios/roadfriendly.lua "' .. d .. '" --quick 2>&1')
  local out = p:read("a"); p:close()
  check(out:find("Conclusion: the paper's leaf%-sprung truck") , "no conclusion: %s", out:sub(-400))
  -- the variant is tuned to 1.5 Hz and zeta 0.25 on its drive group
  local f, D = out:match("the air variant passes it %(f ([%d.]+) Hz, D ([%d.]+)")
  check(f and math.abs(tonumber(f) - 1.5) < 0.02 and math.abs(tonumber(D) - 0.25) < 0.005, "variant f %s D %s", f, D)
  for _, n in ipairs { "roadfriendly_certificates.txt", "roadfriendly.csv", "roadfriendly_dlc.png", "roadfriendly_transient.png" } do
    local g = io.open(d .. "/" .. n); check(g, "%s missing", n); if g then g:close() end
  end
  os.execute('rm -rf "' .. d .. '"')
end)
