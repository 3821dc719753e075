"""A bound on Lua's pattern matching, checked before the match runs (part of the Lua sandbox's setup,
render/scripting/lua.py).

Lua's matcher is C: the sandbox's time bound, a count hook, cannot interrupt it, and a pattern with a
few repetitions backtracks polynomially (`.-.-.-.-x` on a long string without an x). Before
`string.find`, `match`, `gmatch` and `gsub` run a pattern, its worst case is bounded: each
repetition item (`*`, `+`, `-`) can expand at most as far as the longest run of the subject's
characters its class matches, `?` two ways, `%b` and back-references at most the subject's length,
and an unanchored pattern is tried at every position. The product of these is the most steps the
match can take; over MAX_STEPS the call is a located error, before it starts. A plain find (the
fourth argument true) and the cheap case (the product with every run taken as the whole subject)
cost nothing to check."""
from __future__ import annotations

MAX_STEPS = 100_000_000  # Lua's matcher does ~10^8 simple steps in well under a second

# Lua source, run inside the setup with its locals rawfind, rawmatch, rawgmatch, rawgsub, sub and
# max_steps; it replaces the four functions in `string` (the strings' own metatable) before the
# sandbox copies the table
PATTERN_GUARD = r"""
local function class_end(p, i)
  local c = sub(p, i, i)
  if c == "%" then return i + 2 end
  if c == "[" then
    local j = i + 1
    if sub(p, j, j) == "^" then j = j + 1 end
    repeat
      if j > #p then return #p + 1 end  -- malformed: Lua's own matcher says so
      local d = sub(p, j, j)
      j = j + 1
      if d == "%" then j = j + 1 end
    until sub(p, j, j) == "]"
    return j + 1
  end
  return i + 1
end

-- the pattern's items that multiply the work: {"rep", class} for * + -, {"opt"}, {"whole"} (%b, %1)
local function costly_items(p, anchors)
  local list, i, n, anchored = {}, 1, #p, false
  if anchors and sub(p, 1, 1) == "^" then anchored, i = true, 2 end
  while i <= n do
    local c, d = sub(p, i, i), sub(p, i + 1, i + 1)
    if c == "(" or c == ")" or (c == "$" and i == n) then
      i = i + 1
    elseif c == "%" and d == "b" then
      list[#list + 1] = {"whole"}
      i = i + 4
    elseif c == "%" and d == "f" then
      i = class_end(p, i + 2)
    elseif c == "%" and rawfind(d, "^%d$") then
      list[#list + 1] = {"whole"}
      i = i + 2
    else
      local e = class_end(p, i)
      local q = sub(p, e, e)
      if q == "*" or q == "+" or q == "-" then
        list[#list + 1] = {"rep", sub(p, i, e - 1)}
        i = e + 1
      elseif q == "?" then
        list[#list + 1] = {"opt"}
        i = e + 1
      else
        i = e
      end
    end
  end
  return list, anchored
end

local function longest_run(s, class)
  if class == "." then return #s end
  if #class == 1 and not rawfind(class, "^%w$") then class = "%" .. class end  -- a literal punctuation
  local best, init = 0, 1
  while true do
    local a, b = rawfind(s, class .. "+", init)
    if not a then return best end
    if b - a + 1 > best then best = b - a + 1 end
    init = b + 1
  end
end

local function check_pattern(name, s, p, plain, anchors)
  if plain or (type(s) ~= "string" and type(s) ~= "number") or (type(p) ~= "string" and type(p) ~= "number") then
    return
  end
  s, p = tostring(s), tostring(p)
  local n = #s
  local list, anchored = costly_items(p, anchors)
  local start = anchored and 1.0 or n + 1.0  -- floats: an integer product would wrap around
  local cost = start
  for _, item in ipairs(list) do cost = cost * (item[1] == "opt" and 2 or n + 1) end
  if cost <= max_steps then return end
  cost = start
  for _, item in ipairs(list) do
    cost = cost * (item[1] == "opt" and 2 or item[1] == "rep" and longest_run(s, item[2]) + 1 or n + 1)
    if cost > max_steps then
      error(name .. ": the pattern '" .. (#p > 40 and sub(p, 1, 40) .. "..." or p) .. "' may take more than " ..
            string.format("%.0e", max_steps) .. " steps on a subject of " .. n .. " bytes (its repetitions can " ..
            "backtrack): nauscat refuses it, since the script's time bound cannot interrupt Lua's pattern " ..
            "matcher; use a simpler pattern, a shorter string, or a plain find", 0)
    end
  end
end

string.find = function(s, p, init, plain)
  check_pattern("string.find", s, p, plain, true)
  return rawfind(s, p, init, plain)
end
string.match = function(s, p, init)
  check_pattern("string.match", s, p, false, true)
  return rawmatch(s, p, init)
end
string.gmatch = function(s, p)
  check_pattern("string.gmatch", s, p, false, false)
  return rawgmatch(s, p)
end
string.gsub = function(s, p, repl, n)
  check_pattern("string.gsub", s, p, false, true)
  return rawgsub(s, p, repl, n)
end
"""
