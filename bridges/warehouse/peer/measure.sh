#!/usr/bin/env bash
# The original's speed and ours, side by side, on the three set-ups of spec §23 (one random
# learner + heuristic taxis, 10/50/100 taxis in total, tps 1, random spawn, resets included).
#
#   bridges/warehouse/peer/measure.sh [ROUNDS]
#
# Each set-up alternates ROUNDS (default 3) runs of the original (measure.py) and of ours
# (`cargo run --release -p warehouse --example speed`), so both see the same machine load, and
# prints the medians and their ratio as a markdown table.
#
# Environment: PYTHON (default /tmp/whpeer/venv/bin/python, from setup.sh), WAREHOUSE_ORIG,
# WAREHOUSE_REPO (the checkout holding the warehouse crate; default this one),
# CARGO_TARGET_DIR (default /work/target-hp), SEED (default 1),
# ORIG_STEPS_{11,22,41} and OURS_STEPS_{11,22,41} to change the run lengths.
# Without bridges/warehouse/examples/speed.rs in WAREHOUSE_REPO only the original is measured.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
rounds=${1:-3}
py=${PYTHON:-/tmp/whpeer/venv/bin/python}
repo=${WAREHOUSE_REPO:-$(cd "$here/../../.." && pwd)}
seed=${SEED:-1}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-/work/target-hp}
if [ ! -x "$py" ]; then
    echo "measure.sh: no Python at $py: run setup.sh first or set PYTHON" >&2
    exit 2
fi

ours=1
if [ ! -f "$repo/bridges/warehouse/examples/speed.rs" ]; then
    echo "measure.sh: no bridges/warehouse/examples/speed.rs in $repo (set WAREHOUSE_REPO to the" >&2
    echo "  checkout with the warehouse crate); measuring the original only" >&2
    ours=0
else
    echo "measure.sh: building ours in $repo (CARGO_TARGET_DIR=$CARGO_TARGET_DIR)" >&2
    (cd "$repo" && cargo build -q --release -j1 -p warehouse --example speed)
fi

num() { awk '$1 == "steps_per_s" { print $2 }'; }
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR == 0) print "nan"; else if (NR % 2) printf "%.0f\n", v[(NR + 1) / 2]; else printf "%.0f\n", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

setups=("11 10 ${ORIG_STEPS_11:-20000} ${OURS_STEPS_11:-10000000}"
        "22 50 ${ORIG_STEPS_22:-3000} ${OURS_STEPS_22:-3000000}"
        "41 100 ${ORIG_STEPS_41:-1000} ${OURS_STEPS_41:-1000000}")
rows=()
for s in "${setups[@]}"; do
    read -r n taxis osteps usteps <<<"$s"
    o_all=""
    u_all=""
    for r in $(seq 1 "$rounds"); do
        o=$("$py" "$here/measure.py" --width "$n" --height "$n" --taxis "$taxis" --steps "$osteps" --seed "$seed" | num)
        o_all="$o_all $o"
        echo "measure.sh: ${n}x${n}/$taxis round $r original $o" >&2
        if [ "$ours" = 1 ]; then
            u=$(cd "$repo" && cargo run -q --release -j1 -p warehouse --example speed -- \
                --width "$n" --height "$n" --taxis "$taxis" --steps "$usteps" --seed "$seed" | num)
            u_all="$u_all $u"
            echo "measure.sh: ${n}x${n}/$taxis round $r ours $u" >&2
        fi
    done
    om=$(tr ' ' '\n' <<<"$o_all" | grep . | median)
    if [ "$ours" = 1 ]; then
        um=$(tr ' ' '\n' <<<"$u_all" | grep . | median)
        ratio=$(awk -v a="$um" -v b="$om" 'BEGIN { printf "%.0f", a / b }')
        rows+=("| ${n}×${n} / $taxis | $om | $um | ${ratio}× |")
    else
        rows+=("| ${n}×${n} / $taxis | $om | (not built) | — |")
    fi
done

echo
echo "Steps/s, medians of $rounds alternating rounds (seed $seed, tps 1, resets included), $(date -u +%F), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg):"
echo
if [ "$ours" = 1 ]; then
    rev=$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || cat "$repo/COPIED_FROM" 2>/dev/null || echo "?")
    echo "Ours: $repo ($rev), release, single thread. Original: measure.py with $py."
    echo
fi
echo "| grid / taxis | original (Python) | ours (Rust) | ours / original |"
echo "|---|---|---|---|"
printf '%s\n' "${rows[@]}"
