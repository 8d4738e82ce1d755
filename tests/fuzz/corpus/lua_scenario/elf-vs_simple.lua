-- ELF Mini-RTS against AI_SIMPLE (ELF's rule-based opponent the learner trains against), on ELF's seeded generated map with its frame skip of 50
-- (the bridge's defaults). Reward +1/-1 at the end; cost = own units lost per step.
-- Play it: bot-host play --plugin elf --scenario scenarios/elf/vs_simple.lua --agent random

scenario.info{
  name = "vs_simple",
  bridge = "elf",
  api = 1,
  description = "ELF Mini-RTS vs simple",
}

function on_init(cfg)
  cfg.opponent = "simple"
end
