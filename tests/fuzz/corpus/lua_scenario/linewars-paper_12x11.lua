-- Deep Line Wars on the seed paper's 12x11 map against the built-in expert (the paper reports
-- win rates on 12x11, 22x22, 40x30 and 64x64 against it). The 2017 rules, actions and frame
-- skip are the bridge's defaults; reward +1/-1 at the end, cost = health lost per step.
-- Play it: bot-host play --plugin linewars --scenario scenarios/linewars/paper_12x11.lua --agent random

scenario.info{
  name = "paper_12x11",
  bridge = "linewars",
  api = 1,
  description = "Deep Line Wars 12x11 vs the expert (seed paper setting)",
}

function on_init(cfg)
  cfg.map = "12x11"
  cfg.opponent = "expert"
end
