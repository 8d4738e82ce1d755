-- Deep RTS gold collect (docs/games.md §1.8, the original's GoldCollectFifteen): one Peasant on the
-- 10x10 map with the original's Config::defaults(); the episode ends once 10 gold is gathered.
-- Reward: the gold gathered in the step (the original's all-criteria 0/1 reward is
-- cfg.options.compat = "binary_reward"); cost: lava touches (there is no lava here).
-- Rules, reward, cost and termination are the bridge's own (option scenario = "gold_collect");
-- this file selects them and is where a modder reshapes them.
-- Play it: bot-host play --plugin deeprts --scenario scenarios/deeprts/gold_collect.lua --agent rules

scenario.info{
  name = "gold_collect",
  bridge = "deeprts",
  api = 1,
  description = "Deep RTS: gather 10 gold with one Peasant on the 10x10 map",
}

function on_init(cfg)
  cfg.map = "10x10-2p"
  cfg.options.scenario = "gold_collect"
  cfg.options.gold_target = 10
  cfg.options.frame_skip = 1        -- one tick per step, as the original's Python step
  cfg.options.max_steps = 1000
end
