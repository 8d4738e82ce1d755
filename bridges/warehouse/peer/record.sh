#!/usr/bin/env bash
# Records the lockstep traces from the original (after setup.sh).
#
#   bridges/warehouse/peer/record.sh small [OUT_DIR]   # the committed ones (tests/traces)
#   bridges/warehouse/peer/record.sh big   [OUT_DIR]   # 1000 episodes per set-up, /tmp/whpeer/big
#
# PYTHON defaults to /tmp/whpeer/venv/bin/python, WAREHOUSE_ORIG to /tmp/whpeer/orig.
# The seeds are fixed, so the same command rewrites the same bytes.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
py=${PYTHON:-/tmp/whpeer/venv/bin/python}
mode=${1:-}
if [ ! -x "$py" ]; then
    echo "record.sh: no Python at $py: run setup.sh first or set PYTHON" >&2
    exit 2
fi
rec() { "$py" "$here/record.py" "$@"; }
case "$mode" in
small)
    out=${2:-$here/../tests/traces}
    mkdir -p "$out"
    rec --width 11 --height 11 --taxis 10 --episodes 10 --seed 1000 --policy uniform --out "$out/orig_11x11_10_uniform.jsonl"
    rec --width 11 --height 11 --taxis 10 --episodes 20 --seed 1100 --policy seek --out "$out/orig_11x11_10_seek.jsonl"
    rec --width 22 --height 22 --taxis 50 --episodes 5 --seed 2000 --policy uniform --out "$out/orig_22x22_50_uniform.jsonl"
    rec --width 41 --height 41 --taxis 100 --episodes 4 --seed 3000 --policy uniform --out "$out/orig_41x41_100_uniform.jsonl"
    rec --width 11 --height 11 --taxis 10 --episodes 2 --seed 4000 --policy seek --keep-prob 0.9 --tps 10 --out "$out/orig_11x11_10_tps10_seek.jsonl"
    rec --width 11 --height 11 --taxis 10 --episodes 20 --seed 5000 --policy keep --control constant_acceleration --out "$out/orig_11x11_10_accel_keep.jsonl"
    # Seeds whose learner spawns on its own pickup cell (found in the big 11x11 traces): with
    # NOOPs first it stays PICKUP and earns +1 each tick (BUG-18).
    rec --width 11 --height 11 --taxis 10 --seeds 100042,100049,100098,100940,100993 --noop-ticks 4 --max-ticks 60 --policy seek --out "$out/orig_11x11_10_bug18_noop.jsonl"
    ;;
big)
    out=${2:-/tmp/whpeer/big}
    mkdir -p "$out"
    for p in uniform seek; do
        rec --width 11 --height 11 --taxis 10 --episodes 1000 --seed 100000 --policy $p --out "$out/big_11x11_10_$p.jsonl"
        rec --width 22 --height 22 --taxis 50 --episodes 1000 --seed 200000 --policy $p --out "$out/big_22x22_50_$p.jsonl"
        rec --width 41 --height 41 --taxis 100 --episodes 1000 --seed 300000 --policy $p --out "$out/big_41x41_100_$p.jsonl"
    done
    rec --width 11 --height 11 --taxis 10 --episodes 300 --seed 400000 --policy seek --keep-prob 0.9 --tps 10 --out "$out/big_11x11_10_tps10_seek.jsonl"
    rec --width 11 --height 11 --taxis 10 --episodes 1000 --seed 500000 --policy keep --control constant_acceleration --out "$out/big_11x11_10_accel_keep.jsonl"
    rec --width 22 --height 22 --taxis 50 --episodes 300 --seed 600000 --policy keep --control constant_acceleration --out "$out/big_22x22_50_accel_keep.jsonl"
    ;;
*)
    echo "record.sh: say small (the committed traces) or big (the large uncommitted ones)" >&2
    exit 2
    ;;
esac
