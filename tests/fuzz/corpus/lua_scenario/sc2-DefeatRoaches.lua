-- PySC2 mini-game DefeatRoaches (docs/sc2.md §2.4): 9 Marines vs 4 Roaches in waves; +10 per Roach, -1 per Marine, 120 s.
-- The reward is the bridge's own: the change in the curriculum score (Observation.score.score)
-- per step, as PySC2's MiniGame uses it (score_index 0); the map's timer ends the episode.
-- Play it: bot-host --plugin sc2 --scenario scenarios/sc2/DefeatRoaches.lua --agent scripted
-- (or, without the scenario runtime: --map DefeatRoaches).

scenario.info{
  name = "DefeatRoaches",
  bridge = "sc2",
  api = 1,
  description = "PySC2 mini-game DefeatRoaches",
}

function on_init(cfg)
  cfg.map = "DefeatRoaches"
  cfg.options.step_mul = 8          -- PySC2 MiniGame step_mul
  cfg.options.interface = "features"
  cfg.options.resolution = 64
  cfg.options.computer = false      -- the map spawns the enemies itself
end
