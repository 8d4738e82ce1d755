#!/usr/bin/env bash
# Records the games that bridges/elf/tests/lockstep.rs replays, from ELF's own engine.
#
#   bridges/elf/peer/record.sh ELF_PEER [OUT]    (OUT: bridges/elf/tests/elf_traces)
#
# ELF_PEER is a runner built with `build.sh --hide-resources` (bot-host follows the ELF
# version whose resource fields give no sight). Each game leaves NAME.map (ELF's start at tick
# 3), NAME.trace (a `# seats ...` header, then the state every 100 ticks and the end) and,
# when a random player plays, NAME.choices.
set -euo pipefail
bin=${1:?usage: record.sh ELF_PEER [OUT]}
out=${2:-bridges/elf/tests/elf_traces}
mkdir -p "$out"

# record NAME SEED SEAT0 SEAT1 BOT_EVERY [TRACE_EVERY]: the rule bots decide every BOT_EVERY
# ticks, random every 50 (the learner's frame skip); the state is kept every TRACE_EVERY
# ticks (100), often enough that the rule the game stands for shows in it.
record() {
    local name=$1 seed=$2 a=$3 b=$4 every=$5 trace_every=${6:-100}
    local ea=$every eb=$every
    [ "$a" = random ] && ea=50
    [ "$b" = random ] && eb=50
    ELF_PEER_MAP="$out/$name.map" ELF_PEER_ACTIONS="$out/$name.choices" \
        ELF_PEER_TRACE=$trace_every "$bin" "$a" "$ea" "$b" "$eb" 1 "$seed" > "$out/$name.raw"
    {
        echo "# seats $a $b bot_every $every trace $trace_every seed $seed"
        grep -v 'games from seed' "$out/$name.raw"
    } > "$out/$name.trace"
    rm "$out/$name.raw"
    [ -s "$out/$name.choices" ] || rm "$out/$name.choices"
    echo "recorded $name: $(tail -n 1 "$out/$name.trace")"
}

# Each of the first seven games tells a rule of ELF's that bot-host once missed apart: with
# that rule undone, bot-host's trace of the game differs (peer/README.md).
record cell_rounding 28 simple random 20
record shared_path_cache 3 hitandrun simple 1
record counter_attack_tick 25 simple random 20
record search_wraps_at_edge 130 hitandrun simple 1
record locality_border 138 hitandrun simple 1
record attack_on_nobody 177 simple hitandrun 20 20
record resource_sight 298 hitandrun simple 1
record simple_vs_random 5 simple random 20
record random_vs_hitandrun 45 random hitandrun 20
