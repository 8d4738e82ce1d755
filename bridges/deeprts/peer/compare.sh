#!/usr/bin/env bash
# Plays GAMES games per map on the original (drts-peer) and on bot-host's engine and tallies
# where they first differ (README.md in this folder). Big runs stay in OUT (not committed).
#
#   bridges/deeprts/peer/compare.sh PEER MAPS_DIR GAMES TICKS MODE [OUT] [key=value ...]
#
# PEER is drts-peer.sh from build.sh; MODE as the runner's (random:E). Each game g uses seed
# g (1..GAMES). Prints, per map, games compared, ticks compared, games equal, the original's
# crashes, and the first differing field of every differing game.
set -euo pipefail
peer=${1:?usage: compare.sh PEER MAPS_DIR GAMES TICKS MODE [OUT] [key=value ...]}
maps=${2:?maps dir}
games=${3:?games}
ticks=${4:?ticks}
mode=${5:?mode}
out=${6:-/tmp/drts/compare}
shift 6 || shift $#
mkdir -p "$out"
ours=${LOCKSTEP:-${CARGO_TARGET_DIR:-target}/release/examples/deeprts_lockstep}
[ -x "$ours" ] || { echo "compare.sh: $ours missing: cargo build --release -p deeprts --example deeprts_lockstep" >&2; exit 2; }
for map in ${MAPS:-10x10-2p 15x15-2p 15x15-2p-lava 21x21-lava-maze 21x21-lava-maze-narrow}; do
    players=2
    case $map in 21x21-lava-maze*) players=1 ;; esac
    for g in $(seq 1 "$games"); do
        t="$out/$map.$g"
        rc=0
        "$peer" "$maps/$map.json" "$ticks" 10 "$g" "$mode" players=$players "$@" > "$t.theirs" 2> "$t.err" || rc=$?
        "$ours" "$maps/$map.json" "$ticks" 10 "$g" "$mode" players=$players "$@" > "$t.ours"
        echo "$map $g $rc"
    done
done > "$out/index"
python3 - "$out" <<'PY'
import sys, collections
out = sys.argv[1]
per = collections.OrderedDict()
for line in open(f"{out}/index"):
    m, g, rc = line.split()
    s = per.setdefault(m, dict(games=0, ticks=0, equal=0, crashes=0, firsts=collections.Counter()))
    ours = open(f"{out}/{m}.{g}.ours").read().splitlines()
    theirs = open(f"{out}/{m}.{g}.theirs").read().splitlines()
    s["games"] += 1
    if rc != "0":
        s["crashes"] += 1
    tick = 0
    diff = None
    for a, b in zip(ours, theirs):
        if a != b:
            fa, fb = a.split(), b.split()
            field = fa[0]
            for i in range(min(len(fa), len(fb))):
                if fa[i] != fb[i]:
                    field = fa[0] + " " + (fa[i - 1] if i > 0 and not fa[i - 1].lstrip('-').isdigit() else str(i))
                    break
            diff = field
            break
        if a.startswith("tick "):
            tick = int(a.split()[1])
    if diff is None and len(ours) != len(theirs):
        diff = "length"
    if diff is None:
        s["equal"] += 1
        last = [l for l in theirs if l.startswith("end tick") or l.startswith("tick ")]
        tick = int(last[-1].split()[2 if last[-1].startswith("end") else 1]) if last else 0
    else:
        s["firsts"][diff] += 1
    s["ticks"] += tick
for m, s in per.items():
    print(f"{m}: {s['games']} games, {s['ticks']} ticks equal, {s['equal']} games equal, {s['crashes']} original crashes")
    for k, v in s["firsts"].most_common():
        print(f"    first difference `{k}`: {v}")
PY
