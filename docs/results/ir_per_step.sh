#!/usr/bin/env bash
# Instructions per env step of `bot-host play`, old binary against new, by cachegrind (a long
# run minus a short run of the same line, so start-up cancels).
#   OLD=path/to/old/bot-host NEW=path/to/new/bot-host \
#     docs/results/ir_per_step.sh SHORT LONG --plugin deeprts --agent uniform --opponent rules --envs 16
# SHORT and LONG are episode counts; the other arguments go to `play` (with --threads 1 --json).
set -euo pipefail
S=$1; L=$2; shift 2
for v in old new; do
  if [ $v = new ]; then B=${NEW:?set NEW}; else B=${OLD:?set OLD}; fi
  for e in $S $L; do
    out=$(valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
      "$B" play "$@" --episodes "$e" --threads 1 --json 2>&1)
    ir=$(echo "$out" | grep -E 'I\s+refs' | awk '{print $NF}' | tr -d ,)
    steps=$(echo "$out" | grep -o '"steps":[0-9]*' | cut -d: -f2)
    echo "$v $e $ir $steps"
  done
done | python3 -c "
import sys
d = {}
for line in sys.stdin:
    v, e, ir, st = line.split()
    d.setdefault(v, []).append((int(ir), int(st)))
r = {}
for v, ((i1, s1), (i2, s2)) in d.items():
    r[v] = (i2 - i1) / (s2 - s1)
    print(v, f'{r[v]:.0f} instructions per env step over {s2 - s1} steps')
print(f'new/old instructions per step: {r[\"new\"] / r[\"old\"]:.4f}')
"
