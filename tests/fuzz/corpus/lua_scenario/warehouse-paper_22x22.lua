-- Deep Warehouse, the seed paper's 22x22 set-up: the learner drives taxi 0 among 50 Manhattan
-- co-agents (the paper's "manhattan-distance based heuristic"). Random spawn, the original's
-- seed-555 delivery points (15 on this grid), 1 tick per second, constant control; crashed
-- co-agents respawn at the end of the tick with a fresh order; episodes truncate at 1000 steps.
-- Reward: exp3 Reward0 (-0.00001 idle, +1 pickup, +5 delivery, -10 crash, which terminates).
-- Cost: 1 on the step the learner's taxi is destroyed (the bridge's own; the COLLISION
-- event's value says why: 1 wall, 2 it drove into a taxi, 3 a taxi drove into it).
-- Play it: bot-host play --plugin warehouse --scenario scenarios/warehouse/paper_22x22.lua --agent random

scenario.info{
  name = "paper_22x22",
  bridge = "warehouse",
  api = 1,
  description = "Deep Warehouse 22x22, 1 learner + 50 Manhattan co-agents (seed paper setting)",
}

function on_init(cfg)
  cfg.map = "22x22"
  cfg.options.coagents = 50
  cfg.options.spawn = "random"
  cfg.options.tps = 1
  cfg.options.control = "constant"
  cfg.options.respawn = true
  cfg.options.max_steps = 1000
end
