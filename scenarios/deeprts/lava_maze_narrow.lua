-- Deep RTS lava maze, the hard variant: the seed's long route in a maze of one-tile grass
-- corridors between lava rings (21x21, gold in the middle). The lava-free route from the spawn
-- is 113 steps, so the seed's score optimalRoute*2 - t runs from 0 to 113 (its Table 5 reports
-- 91-100). Every episode starts at the spawn, where lava lies on 6 of the 8 neighbours: random
-- play dies within a few steps and essentially never arrives. Lava is reward -10 and cost 1.
-- Play it: bot-host play --plugin deeprts --scenario lava_maze_narrow --agent uniform

scenario.info{
  name = "lava_maze_narrow",
  bridge = "deeprts",
  api = 1,
  description = "Deep RTS: the narrow 113-step lava maze from its entrance; reward 2*optimal - t, -10 and cost 1 per lava touch",
}

function on_init(cfg)
  cfg.map = "21x21-lava-maze-narrow"
  cfg.options.scenario = "lava_maze"
  cfg.options.start = "spawn"
  cfg.options.tile_damage_modifier = 100
end
