-- microRTS on bases8x8 against WorkerRush, the classic first opponent of the competitions.
-- Rules (unit type table v2), reward and cost (own units lost) are the bridge's defaults.
-- Play it: bot-host play --plugin microrts --scenario scenarios/microrts/vs_workerrush.lua --agent random

scenario.info{
  name = "vs_workerrush",
  bridge = "microrts",
  api = 1,
  description = "microRTS bases8x8 vs WorkerRush",
}

function on_init(cfg)
  cfg.map = "bases8x8"
  cfg.opponent = "workerrush"
end
