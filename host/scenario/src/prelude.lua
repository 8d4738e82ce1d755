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
-- `fallback(self, key)`, `#view` through `len`.
local function view(name, methods, fallback, len)
  if fallback then setmetatable(methods, { __index = fallback, __metatable = false }) end
  local proxy = setmetatable({}, {
    __index = methods,
    __newindex = refuse_write(name),
    __len = len,
    __metatable = false,
  })
  frozen[proxy] = true
  return proxy
end

-- No script may reach or change the metatable shared by every string.
getmetatable("").__metatable = false
string.dump = nil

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
