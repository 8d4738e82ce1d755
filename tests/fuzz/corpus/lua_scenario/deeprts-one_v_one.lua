-- Deep RTS one versus one (docs/games.md §1.8 GeneralAIOneVersusOne flags; the seed paper's 10x10
-- round robin): two players on the 10x10 map, each with a Peasant that builds a free Town
-- Hall; Barracks, Footmen and Archers on; instant building; 1000 gold, lumber and stone each.
-- The game ends when a player is defeated (§1.4). Reward +1 / -1 at the end (option
-- reward = "score" adds score-difference shaping); cost: own units lost.
-- The seed's 13-action variant: cfg.options.actions = "seed13".
-- Rules, reward, cost and termination are the bridge's own (option scenario = "one_v_one").
-- Play it: bot-host play --plugin deeprts --scenario scenarios/deeprts/one_v_one.lua --agent random --opponent rules

scenario.info{
  name = "one_v_one",
  bridge = "deeprts",
  api = 1,
  description = "Deep RTS: 1v1 on the 10x10 map against the rule-based bot",
}

function on_init(cfg)
  cfg.map = "10x10-2p"
  cfg.opponent = "rules"
  cfg.options.scenario = "one_v_one"
  cfg.options.cost = "unit_lost"
end
