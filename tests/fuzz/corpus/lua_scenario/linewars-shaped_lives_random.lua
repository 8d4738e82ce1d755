-- Training-only shaping for Deep Line Wars under the default rules and map: the bridge's
-- terminal +1/-1 plus PER_LIFE for every life the enemy loses, minus PER_LIFE for every life
-- the agent loses. Changes no rule, map or option; the opponent comes from --opponent.
scenario.info{
  name = "shaped_lives_random",
  bridge = "linewars",
  api = 1,
  description = "linewars defaults; reward shaped by lives taken and lost",
}

local PER_LIFE = 0.04

function on_init(cfg)
end

local me
local function agent_player()
  if me == nil then
    for i, p in ipairs(spec.players) do
      if p.driver == "host" then me = i - 1 break end
    end
  end
  return me
end

function reward(obs, events)
  local p = agent_player()
  local taken = events:sum(kind.LIFE_LOST, 1 - p)
  local lost = events:sum(kind.LIFE_LOST, p)
  return PER_LIFE * (taken - lost)
end
