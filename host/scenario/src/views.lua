-- Builds the `obs` and `events` views over the Rust accessors in `r` (integer arguments
-- only, so that no string crosses into Rust on the hot path); `view` is the prelude's
-- read-only proxy maker. Runs once per state, outside the sandbox.
local r, view = ...
local type, pairs = type, pairs

local vector_index, plane_index = {}, {}
local vector, plane = r.vector, r.plane
local m = { vector = vector, plane = plane, reward = r.reward, cost = r.cost }
function m.vector_named(self, name, slot)
  local i = vector_index[name]
  if i == nil then r.unknown("obs:vector_named", false, name) end
  return vector(self, i, slot)
end
function m.plane_named(self, name, y, x, slot)
  local c = plane_index[name]
  if c == nil then r.unknown("obs:plane_named", true, name) end
  return plane(self, c, y, x, slot)
end
local obs_fields = { step = r.step, env = r.env }
local obs = view("obs", m, function(_, k)
  local get = obs_fields[k]
  if get then return get() end
end)

local event_fields = {
  kind = r.kind, player = r.player, unit = r.unit, x = r.x, y = r.y, value = r.value,
  name = r.name,
}
local describe = r.describe
local cache = {}
local function event(i)
  local e = cache[i]
  if e == nil then
    e = view("event", {}, function(_, k)
      local get = event_fields[k]
      if get then return get(i) end
    end, nil, function() return describe(i) end)
    cache[i] = e
  end
  return e
end

local len = r.len
local events = view("events", { count = r.count, sum = r.sum }, function(_, i)
  if type(i) == "number" and i >= 1 and i <= len() then return event(i) end
end, len)

-- At bind: the spec's constants (`obs.slot_count`...) and name → index tables.
local function bind(constants, vectors, planes)
  for k, v in pairs(constants) do m[k] = v end
  vector_index, plane_index = vectors, planes
end

-- Runs an `on_event` handler on event `i` of the current step.
local function dispatch(handler, i) return handler(event(i), obs) end

return obs, events, bind, dispatch
