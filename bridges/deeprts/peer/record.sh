#!/usr/bin/env bash
# Records the games that bridges/deeprts/tests/lockstep.rs replays, from the original engine.
#
#   bridges/deeprts/peer/record.sh PEER [OUT]    (OUT: bridges/deeprts/tests/deeprts_traces)
#
# PEER is drts-peer.sh from build.sh. Each game leaves NAME.trace: a `# args ...` line (the
# runner's arguments, the map named by its file in scenarios/deeprts/maps/), then the peer's
# output. A scripted game's script is NAME.script beside it (committed, not generated).
set -euo pipefail
peer=${1:?usage: record.sh PEER [OUT]}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
out=${2:-$root/bridges/deeprts/tests/deeprts_traces}
maps=$root/scenarios/deeprts/maps
mkdir -p "$out"

# record NAME MAP TICKS K SEED MODE [key=value ...]; MODE `script` means script:NAME.script.
record() {
    local name=$1 map=$2 ticks=$3 k=$4 seed=$5 mode=$6
    shift 6
    local run_mode=$mode
    [ "$mode" = script ] && run_mode="script:$out/$name.script"
    {
        echo "# args $map $ticks $k $seed $mode $*"
        "$peer" "$maps/$map.json" "$ticks" "$k" "$seed" "$run_mode" "$@"
    } > "$out/$name.trace"
    echo "recorded $name: $(tail -n 1 "$out/$name.trace")"
}

record random_10x10_s2 10x10-2p 3000 50 2 random:1
record random_10x10_s3 10x10-2p 3000 50 3 random:1
record random_10x10_s4 10x10-2p 3000 50 4 random:1
record random_15x15_s2 15x15-2p 3000 50 2 random:1
record random_15x15_s5 15x15-2p 3000 50 5 random:1
record random_lava_s6 15x15-2p-lava 3000 50 6 random:1
record random_maze_s1 21x21-lava-maze-narrow 3000 50 1 random:1 players=1
record random_maze_s2 21x21-lava-maze-narrow 3000 50 2 random:10 players=1
record every10_15x15_s3 15x15-2p 3000 50 3 random:10
record scripted_15x15 15x15-2p 540 10 1 script
# one_v_one's flags (instant Town Hall, Barracks, Archer, 1000 of each resource)
record one_v_one_flags_10x10_s1 10x10-2p 3000 50 1 random:1 barracks=1 archer=1 instant_town_hall=1 start_gold=1000 start_lumber=1000 start_stone=1000
record one_v_one_flags_15x15_s3 15x15-2p 3000 50 3 random:10 barracks=1 archer=1 instant_town_hall=1 start_gold=1000 start_lumber=1000 start_stone=1000
record one_v_one_flags_10x10_s74 10x10-2p 3000 50 74 random:10 barracks=1 archer=1 instant_town_hall=1 start_gold=1000 start_lumber=1000 start_stone=1000
# rich enough for Barracks, Footmen and Archers
record rich_10x10_s3 10x10-2p 3000 50 3 random:1 barracks=1 archer=1 start_gold=5000 start_lumber=5000
