-- Deep RTS lava maze with its reward shaped by progress along the lava-free route: the default
-- maze and starts of lava_maze.lua, plus, every step, the route steps the walker gained on the
-- gold (ROUTE_TO_GOLD events) times PER_STEP. A death ends the episode without shaping (the
-- -10 of the lava touch stays). Walkers start anywhere in the maze (start=anywhere), so that
-- every corridor is seen from the first episodes. The seed's score is unchanged; evaluate on
-- lava_maze.lua from the entrance (--option start=spawn).
scenario.info{
  name = "lava_maze_shaped",
  bridge = "deeprts",
  api = 1,
  description = "Deep RTS lava maze, reward shaped by route progress (train here, evaluate on lava_maze)",
}

local PER_STEP = 1.0
-- Per env: the walker's route length after the previous step (nil at the start and after death).
local last = {}

function on_init(cfg)
  cfg.map = "21x21-lava-maze"
  cfg.options.scenario = "lava_maze"
  cfg.options.tile_damage_modifier = 100
  cfg.options.start = "anywhere"
end

function on_reset(seed, env)
  last[env] = nil
end

function reward(obs, events)
  local now = events:sum(kind.BRIDGE_DEFINED, 0)
  local before = last[obs.env]
  last[obs.env] = now >= 0 and now or nil
  if before and now >= 0 then return PER_STEP * (before - now) end
  return 0
end
