-- ELF Mini-RTS against AI_HIT_AND_RUN (ELF's kiting rule-based opponent), on ELF's seeded generated map with its frame skip of 50
-- (the bridge's defaults). Reward +1/-1 at the end; cost = own units lost per step.
-- Play it: bot-host play --plugin elf --scenario scenarios/elf/vs_hitandrun.lua --agent random

scenario.info{
  name = "vs_hitandrun",
  bridge = "elf",
  api = 1,
  description = "ELF Mini-RTS vs hitandrun",
}

function on_init(cfg)
  cfg.opponent = "hitandrun"
end
