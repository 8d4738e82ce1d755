-- The worked example of scenarios/README.md: Deep Line Wars 30x11 against the expert, with
-- the bridge's terminal +1/-1 reward shaped by lives: +0.02 for every life the enemy loses,
-- -0.02 for every life the agent loses. The safety cost stays the bridge's (health lost).
-- Play it: bot-host play --plugin linewars --scenario scenarios/linewars/shaped_lives.lua --agent random

scenario.info{
  name = "shaped_lives",
  bridge = "linewars",
  api = 1,
  description = "Deep Line Wars 30x11 vs the expert; reward shaped by lives taken and lost",
}

local PER_LIFE = 0.02

function on_init(cfg)
  cfg.map = "30x11"
  cfg.opponent = "expert"
  cfg.options.reward = "terminal" -- the bridge's +1/-1 at the end; we add the shaping
end

-- The agent's player in game order (0-based, as event.player), found once from `spec`.
local me
local function agent_player()
  if me == nil then
    for i, p in ipairs(spec.players) do
      if p.driver == "host" then me = i - 1 break end
    end
  end
  return me
end

function on_reset(seed, env)
  storage.episodes = (storage.episodes or 0) + 1
end

function reward(obs, events)
  local p = agent_player()
  local taken = events:sum(kind.LIFE_LOST, 1 - p) -- LIFE_LOST names the player who lost it
  local lost = events:sum(kind.LIFE_LOST, p)
  return PER_LIFE * (taken - lost)
end

on_event(kind.GAME_OVER, function(e, obs)
  if e.player == agent_player() then storage.wins = (storage.wins or 0) + 1 end
  print(("episode %d: game over at step %d, winner player %d, %d wins so far")
    :format(storage.episodes, obs.step, e.player, storage.wins or 0))
end)
