-- Builds the sandbox a scenario runs in. Runs once per state, with the real globals, before any
-- scenario code; everything it does not put into `env` stays out of the scenario's reach.
-- `host` holds the Rust functions: log, load, compile_module, on_event, info, exceeded, kinds.
local host = ...

local setmetatable, getmetatable, rawset, rawget, rawequal, rawlen =
  setmetatable, getmetatable, rawset, rawget, rawequal, rawlen
local next, type, error, tostring, tonumber, select, pairs, ipairs, assert =
  next, type, error, tostring, tonumber, select, pairs, ipairs, assert
local pcall, xpcall = pcall, xpcall
local concat = table.concat
local exceeded = host.exceeded

-- Read-only proxies. `frozen` remembers them so that `rawset` refuses them too.
local frozen = setmetatable({}, { __mode = "k" })

local function refuse_write(name)
  return function(_, k)
    error("`" .. name .. "` is read-only (cannot set `" .. tostring(k) .. "`)", 2)
  end
end

local function freeze(t, name)
  local proxy = setmetatable({}, {
    __index = t,
    __newindex = refuse_write(name),
    __pairs = function() return next, t, nil end,
    __len = function() return #t end,
    __metatable = false,
  })
  frozen[proxy] = true
  return proxy
end

local function deep_freeze(t, name)
  local copy = {}
  for k, v in next, t do
    if type(v) == "table" then v = deep_freeze(v, name .. "." .. tostring(k)) end
    copy[k] = v
  end
  return freeze(copy, name)
end

-- A view over Rust data: fixed methods and constants in `methods`, per-step fields through
-- `fallback(self, key)`, `#view` through `len`, `tostring(view)` through `tostr`.
local function view(name, methods, fallback, len, tostr)
  if fallback then setmetatable(methods, { __index = fallback, __metatable = false }) end
  local proxy = setmetatable({}, {
    __index = methods,
    __newindex = refuse_write(name),
    __len = len,
    __tostring = tostr,
    __metatable = false,
  })
  frozen[proxy] = true
  return proxy
end

-- No script may reach or change the metatable shared by every string.
getmetatable("").__metatable = false
string.dump = nil

-- Lua's pattern matcher backtracks inside one C call, where no instruction limit can reach
-- it (`("a"):rep(60):find(("-."):rep(9))` would run for hours). Bound its worst case:
-- C(n + q, q) attempts per start position for q quantifiers (`*`, `+`, `-`) on n bytes.
local PATTERN_BUDGET = 2e8
local sbyte, format = string.byte, string.format

local function pattern_cost(p, n)
  local q, i, len = 0, 1, #p
  local anchored = sbyte(p, 1) == 94 -- ^
  if anchored then i = 2 end
  local function skip_set(j) -- j at '['; returns the index after the closing ']'
    j = j + 1
    if sbyte(p, j) == 94 then j = j + 1 end
    if sbyte(p, j) == 93 then j = j + 1 end
    while j <= len and sbyte(p, j) ~= 93 do
      if sbyte(p, j) == 37 then j = j + 1 end
      j = j + 1
    end
    return j + 1
  end
  while i <= len do
    local c = sbyte(p, i)
    if c == 37 then -- %
      local d = sbyte(p, i + 1)
      if d == 98 then i = i + 4 -- %bxy
      elseif d == 102 then i = skip_set(i + 2) -- %f[set]
      else i = i + 2 end
    elseif c == 91 then i = skip_set(i) -- [set]
    else i = i + 1 end
    local after = sbyte(p, i)
    if after == 42 or after == 43 or after == 45 then q = q + 1; i = i + 1 -- * + -
    elseif after == 63 then i = i + 1 end -- ?
  end
  local cost = anchored and 1 or n + 1
  for k = 1, q do
    cost = cost * (n + k) / k
    if cost > PATTERN_BUDGET then break end
  end
  return cost
end

local function guarded(name, f, plain_at)
  return function(s, p, ...)
    local ts = type(s)
    if type(p) == "string" and (ts == "string" or ts == "number")
        and not (plain_at and (select(plain_at, ...))) then
      local n = ts == "string" and #s or #tostring(s)
      if pattern_cost(p, n) > PATTERN_BUDGET then
        error(format("%s: pattern %q is too complex for a %d-byte subject (the sandbox bounds "
          .. "pattern backtracking to %d steps)", name, p, n, PATTERN_BUDGET), 2)
      end
    end
    return f(s, p, ...)
  end
end
string.find = guarded("string.find", string.find, 2)
string.match = guarded("string.match", string.match)
string.gmatch = guarded("string.gmatch", string.gmatch)
string.gsub = guarded("string.gsub", string.gsub)

-- Other C loops whose length a script controls without paying for it in memory:
-- `("").rep` copies nothing 2^62 times; `table.insert`/`remove`/`move` walk a border or a
-- range that a sparse table can make astronomically long.
local rep = string.rep
string.rep = function(s, n, sep)
  if type(n) == "number" and n > 0 and (s == "" and (sep == nil or sep == "")) then
    return ""
  end
  return rep(s, n, sep)
end

local MAX_SPAN = 1 << 24 -- more elements than 64 MiB of memory can hold
local function span_check(name, count)
  if count > MAX_SPAN then
    error(format("%s: %d elements is more than the sandbox allows (%d)", name, count, MAX_SPAN), 3)
  end
end
local insert, remove, move = table.insert, table.remove, table.move
table.insert = function(t, ...)
  if type(t) == "table" then span_check("table.insert", #t) end
  return insert(t, ...)
end
table.remove = function(t, ...)
  if type(t) == "table" then span_check("table.remove", #t) end
  return remove(t, ...)
end
table.move = function(a, f, e, t, b)
  if math.type(f) and math.type(e) then span_check("table.move", e - f + 1) end
  return move(a, f, e, t, b)
end

-- A limit hit inside `pcall` (or a coroutine) must still end the hook call.
local function pass(ok, ...)
  if not ok then
    local limit = exceeded()
    if limit then error(limit, 0) end
  end
  return ok, ...
end

local co = coroutine
local safe_coroutine = {
  create = co.create, isyieldable = co.isyieldable, running = co.running,
  status = co.status, wrap = co.wrap, yield = co.yield,
  resume = function(c, ...) return pass(co.resume(c, ...)) end,
  close = function(c) return pass(co.close(c)) end,
}

local env = {}
env._G = env
env._VERSION = _VERSION
for _, k in ipairs({ "assert", "error", "ipairs", "next", "pairs", "rawequal", "rawget",
                     "rawlen", "select", "tonumber", "tostring", "type", "getmetatable" }) do
  env[k] = _G[k]
end

env.pcall = function(f, ...) return pass(pcall(f, ...)) end
env.xpcall = function(f, h, ...) return pass(xpcall(f, h, ...)) end

env.rawset = function(t, k, v)
  if frozen[t] then error("cannot rawset a read-only table", 2) end
  return rawset(t, k, v)
end

env.setmetatable = function(t, mt)
  if type(mt) == "table" and rawget(mt, "__gc") ~= nil then
    error("__gc metamethods are not allowed in scenarios (finalizers run at unpredictable times)", 2)
  end
  return setmetatable(t, mt)
end

env.print = function(...)
  local parts = {}
  for i = 1, select("#", ...) do parts[i] = tostring((select(i, ...))) end
  host.log(concat(parts, "\t"))
end

env.load = function(chunk, name, mode, chunk_env)
  return host.load(chunk, name, mode, chunk_env or env)
end

local loaded, LOADING = {}, {}
env.require = function(name)
  if type(name) ~= "string" then
    error("require: the module name must be a string, got " .. type(name), 2)
  end
  local have = loaded[name]
  if have == LOADING then error("require(\"" .. name .. "\"): the module requires itself", 2) end
  if have ~= nil then return have end
  local f = host.compile_module(name, env)
  loaded[name] = LOADING
  local ok, result = pcall(f, name)
  if not ok then
    loaded[name] = nil
    error(result, 0)
  end
  if result == nil then result = true end
  loaded[name] = result
  return result
end

env.string = freeze(string, "string")
env.table = freeze(table, "table")
env.math = freeze(math, "math")
env.utf8 = freeze(utf8, "utf8")
env.coroutine = freeze(safe_coroutine, "coroutine")
env.kind = freeze(host.kinds, "kind")
env.scenario = freeze({ info = host.info }, "scenario")
env.on_event = host.on_event
env.storage = {}

return env, deep_freeze, view
