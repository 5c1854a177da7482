-- test_examples.lua — the manual's examples are what vrsh prints: every
-- .EX block of vrsh-lua(7)'s EXAMPLES and RESULTS runs (the blocks of one
-- subsection as one script, in a fresh directory, as `vrsh -q`), and each
-- "--> ..." line must be what the code above it printed: numbers to the
-- digits shown, words exactly; "--> ..." alone stands for any lines.
local H = require "vrsh.help"
local VRSH = os.getenv("VRSH") or "./vrsh"
local here = io.popen("pwd"):read("l")
local bin = VRSH:sub(1, 1) == "/" and VRSH or (here .. "/" .. VRSH)

local src = assert(vrsh.embedded("man/vrsh-lua.7"))

-- the example scripts: {title =, segments = {{code = {...}, expect = {...}}, ...}}
local function examples(section)
  local body = assert(src:match("\n%.SH " .. section .. "\n(.-)\n%.SH "), "no section " .. section)
  local out, cur = {}, nil
  local lines = {}
  for l in (body .. "\n"):gmatch("(.-)\n") do lines[#lines + 1] = l end
  local i = 1
  while i <= #lines do
    local l = lines[i]
    local title = l:match('^%.SS "?([^"]+)"?$')
    if title then cur = nil; out.pending = title end
    if l == ".EX" then
      local block = { ".EX" }
      i = i + 1
      while lines[i] ~= ".EE" do block[#block + 1] = lines[i]; i = i + 1 end
      block[#block + 1] = ".EE"
      if not cur then cur = { title = out.pending or section, segments = { { code = {}, expect = {} } } }; out[#out + 1] = cur end
      for _, t in ipairs(H.render(block, 0)) do
        local segs = cur.segments
        local e = t:match("^%-%->%s?(.*)$")
        if e then segs[#segs].expect[#segs[#segs].expect + 1] = e
        else
          if #segs[#segs].expect > 0 then segs[#segs + 1] = { code = {}, expect = {} } end
          segs[#segs].code[#segs[#segs].code + 1] = t
        end
      end
    end
    i = i + 1
  end
  out.pending = nil
  return out
end

-- does printed line `got` read as the shown line `want`?
local function same_line(got, want)
  local g, w = {}, {}
  for x in got:gmatch("%S+") do g[#g + 1] = x end
  for x in want:gmatch("%S+") do w[#w + 1] = x end
  if #g ~= #w then return false end
  for k = 1, #w do
    local wn, gn = tonumber(w[k]), tonumber(g[k])
    if wn and gn then
      local dec = w[k]:match("%.(%d+)") or ""
      local tol = 0.5 * 10 ^ -#dec
      if w[k]:find("[eE]") then tol = math.abs(wn) * 5e-3 end
      if math.abs(gn - wn) > tol * (1 + 1e-9) then return false end
    elseif g[k] ~= w[k] then
      return false
    end
  end
  return true
end

-- match the lines of one segment's output against its expectations
local function match(out, expect)
  local function rec(i, j)
    if j > #expect then return i > #out end
    if expect[j] == "..." then
      for k = i, #out + 1 do if rec(k, j + 1) then return true end end
      return false
    end
    return i <= #out and same_line(out[i], expect[j]) and rec(i + 1, j + 1)
  end
  return rec(1, 1)
end

local function run(ex)
  local dir = os.tmpname()
  os.remove(dir)
  assert(os.execute("mkdir -p " .. dir))
  local parts = {}
  for k, seg in ipairs(ex.segments) do
    parts[#parts + 1] = table.concat(seg.code, "\n")
    parts[#parts + 1] = string.format('io.write("\\001", %d, "\\n")', k)   -- the end of segment k's output
  end
  local f = assert(io.open(dir .. "/example.lua", "w"))
  f:write(table.concat(parts, "\n"), "\n")
  f:close()
  local p = io.popen(string.format("cd %s && %s -q example.lua 2>&1; echo \"status $?\"", dir, bin))
  local text = p:read("a")
  p:close()
  os.execute("rm -rf " .. dir)
  return text
end

local total = 0
for _, section in ipairs { "EXAMPLES", "RESULTS" } do
  for _, ex in ipairs(examples(section)) do
    local n = 0
    for _, seg in ipairs(ex.segments) do n = n + #seg.expect end
    total = total + n
    test(string.format("%s: \"%s\" runs and prints what the manual shows (%d lines)", section, ex.title, n), function()
      local text = run(ex)
      check(text:match("status 0\n$"), "the example failed:\n%s", text)
      local k = 0
      for chunk in text:gmatch("(.-)\1%d+\n") do
        k = k + 1
        local seg = ex.segments[k]
        local out = {}
        for l in chunk:gmatch("(.-)\n") do out[#out + 1] = l end
        if #seg.expect > 0 then
          check(match(out, seg.expect), "after\n  %s\nprinted\n  %s\nbut the manual shows\n  %s",
            table.concat(seg.code, "\n  "), table.concat(out, "\n  "), table.concat(seg.expect, "\n  "))
        end
      end
      check(k == #ex.segments, "%d of %d segments ran", k, #ex.segments)
    end)
  end
end
test("the examples show output lines at all", function() check(total >= 20, "only %d output lines", total) end)
