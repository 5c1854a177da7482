-- progress.lua — the progress bar of batches and sweeps, on stderr:
--   [##########..........]  120/200  60%  elapsed 0:12  ETA 0:08
-- Drawn only when stderr is a terminal and vrsh is not quiet (the host's
-- global `vrsh` = {quiet=, tty=}; no `vrsh` table: not quiet, and stderr is
-- asked directly).  require "vrsh.progress".new(total [, opts]) -> bar with
-- bar:update(done [, elapsed]) and bar:finish(); opts: label, quiet, force.
local M = {}

local tty_cache
local function stderr_is_tty()
  local v = rawget(_G, "vrsh")
  if type(v) == "table" and v.tty ~= nil then return v.tty and true or false end
  if tty_cache == nil then tty_cache = os.execute("[ -t 2 ]") == true end
  return tty_cache
end

local function quiet()
  local v = rawget(_G, "vrsh")
  return type(v) == "table" and v.quiet and true or false
end

-- should a bar be drawn? opts.force draws always, opts.quiet never
function M.enabled(opts)
  opts = opts or {}
  -- on a cluster only rank 0 shows progress (vrsh-lua(7), RUNNING ON A CLUSTER)
  local v = rawget(_G, "vrsh")
  if v and v.rank and v.rank() ~= 0 then return false end
  if opts.force then return true end
  if opts.quiet then return false end
  return not quiet() and stderr_is_tty()
end

local function hms(s)
  if s ~= s or s == math.huge or s < 0 then return "--:--" end
  s = math.floor(s + 0.5)
  local h, m = s // 3600, (s % 3600) // 60
  if h > 0 then return string.format("%d:%02d:%02d", h, m, s % 60) end
  return string.format("%d:%02d", m, s % 60)
end
M.hms = hms

-- the text of the bar (no escape codes): done of total after elapsed seconds
function M.line(done, total, elapsed, label, width)
  width = width or 24
  local frac = total > 0 and done / total or 1
  if frac > 1 then frac = 1 end
  local fill = math.floor(frac * width + 0.5)
  local eta = done > 0 and elapsed * (total - done) / done or 0 / 0
  if done >= total then eta = 0 end
  local w = #tostring(total)
  return string.format("%s[%s%s] %" .. w .. "d/%d %3d%%  elapsed %s  ETA %s", label and (label .. " ") or "",
    string.rep("#", fill), string.rep(".", width - fill), done, total,
    math.floor(frac * 100), hms(elapsed), hms(eta))
end

function M.new(total, opts)
  opts = opts or {}
  local bar = { total = total, on = M.enabled(opts), label = opts.label, out = opts.out or io.stderr,
                start = os.time(), last = -1, drawn = false, drawn_at = 0 }
  function bar.update(self, done, elapsed)
    if not self.on or done == self.last then return end
    elapsed = elapsed or os.difftime(os.time(), self.start)
    -- at most 10 redraws a second, but always the last one
    if self.drawn and done < self.total and elapsed - self.drawn_at < 0.1 then return end
    self.last, self.drawn_at = done, elapsed
    self.out:write("\r", M.line(done, self.total, elapsed, self.label), "\27[K")
    self.out:flush()
    self.drawn = true
  end
  -- the bar is cleared, except when a Ctrl-C stopped the work: then it stays
  -- as it was, and the session's "interrupted" follows on the next line
  function bar.finish(self)
    local v = rawget(_G, "vrsh")
    local stopped = type(v) == "table" and type(v.interrupted) == "function" and v.interrupted()
    if self.drawn and not stopped then self.out:write("\r\27[K"); self.out:flush() end
    self.drawn = false
  end
  return bar
end

-- progress.callback(total [, opts]) -> update(done, total, elapsed), finish():
-- the functions simulate_batch calls from the main thread; nil, nil when no
-- bar is to be drawn (so the batch does not call back at all).
function M.callback(total, opts)
  if not M.enabled(opts) then return nil, nil end
  local bar = M.new(total, opts)
  return function(done, _, elapsed) bar:update(done, elapsed) end, function() bar:finish() end
end

return M
