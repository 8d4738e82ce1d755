-- microRTS with the shaped reward of Gym-μRTS (Huang et al. 2021, "Gym-μRTS: Toward Affordable
-- Full Game Real-time Strategy Games Research with Deep Reinforcement Learning"): the weighted
-- sum win 10, resource gathered 1, worker produced 1, building produced 0.2, valid attack 1,
-- combat unit produced 4. Map, opponent and options are left as the command line sets them:
--
--   bot-host train --plugin microrts --scenario scenarios/microrts/shaped_gym.lua \
--     --map maps/8x8/basesWorkers8x8A.xml --opponent randombiased --option skip_busy=true \
--     --agent ppo --steps N --out DIR
--
-- (`skip_busy` makes a step last until one of the agent's units can be ordered again, so no
-- step is spent on cycles where NONE is the only legal order; the rewards of the skipped
-- cycles arrive with the step.)
--
-- How the terms map onto the bridge's events (bridges/microrts/README.md, "Events"):
-- * win: the bridge's own terminal reward (+1 win, -1 loss, 0 draw) stays the outcome; this
--   file adds 9 times it at the game's end, so the step's total is 10 times the outcome.
-- * resource gathered: Gym-μRTS pays 1 for the harvest (the bridge's kind BRIDGE_DEFINED,
--   RESOURCE_HARVESTED) and 1 for the return to a base (RESOURCE_GATHERED), both of the agent.
-- * worker / combat unit produced: UNIT_CREATED of the agent, by unit type (Worker 3;
--   Light 4, Heavy 5, Ranged 6); building produced: BUILDING_DONE of the agent.
-- * valid attack: DAMAGE whose victim is the enemy (a landed attack; the two-player game
--   means the attacker is the agent).

scenario.info{
  name = "shaped_gym",
  bridge = "microrts",
  api = 1,
  description = "microRTS with Gym-μRTS's shaped reward (win 10, gather 1, worker 1, building 0.2, attack 1, combat unit 4)",
}

local WIN = 10
local GATHER = 1
local WORKER = 1
local BUILDING = 0.2
local ATTACK = 1
local COMBAT = 4

-- The bridge's harvest event (bridges/microrts/README.md, "Events").
local RESOURCE_HARVESTED = kind.BRIDGE_DEFINED

local WORKER_TYPE = 3
local LIGHT_TYPE, HEAVY_TYPE, RANGED_TYPE = 4, 5, 6

-- The agent's player in game order (0-based, as event.player), found once from `spec`.
local me
local function agent_player()
  if me == nil then
    for i, p in ipairs(spec.players) do
      if p.driver == "host" then
        me = i - 1
        break
      end
    end
    assert(me ~= nil, "shaped_gym: no host player in the line-up")
  end
  return me
end

-- The command line's map stands; the opponent is RandomBiasedAI's twin unless one is given.
function on_init(cfg)
  if cfg.opponent == nil then cfg.opponent = "randombiased" end
end

function reward(obs, events)
  if #events == 0 then
    return nil
  end
  local p = agent_player()
  local r = GATHER * (events:count(kind.RESOURCE_GATHERED, p) + events:count(RESOURCE_HARVESTED, p))
    + ATTACK * events:count(kind.DAMAGE, 1 - p)
    + BUILDING * events:count(kind.BUILDING_DONE, p)
  if events:count(kind.UNIT_CREATED, p) > 0 then
    for _, e in ipairs(events) do
      if e.kind == kind.UNIT_CREATED and e.player == p then
        local u = e.unit
        if u == WORKER_TYPE then
          r = r + WORKER
        elseif u == LIGHT_TYPE or u == HEAVY_TYPE or u == RANGED_TYPE then
          r = r + COMBAT
        end
      end
    end
  end
  if events:count(kind.GAME_OVER) > 0 then
    r = r + (WIN - 1) * obs:reward()
  end
  return r
end
