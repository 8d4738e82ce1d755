#!/usr/bin/env python3
"""Counts what recorded traces cover: episodes, ticks, how episodes ended, learner and co-agent
events, so a reader sees which rules a trace file exercises. Reads traces only; needs no numpy.

    python3 bridges/warehouse/peer/summary.py FILE.jsonl...
"""

import json
import sys
from collections import Counter

DESTROYED, INACTIVE, PICKUP, DELIVERY = 4, 5, 2, 3


def summarize(path):
    c = Counter()
    rewards = Counter()
    with open(path) as f:
        for line in f:
            ep = json.loads(line)
            ticks = ep["ticks"]
            c["episodes"] += 1
            c["ticks"] += len(ticks)
            c["terminal"] += 1 if ticks and ticks[-1]["terminal"] else 0
            c["orders_in_ticks"] += sum(len(t["orders"]) for t in ticks)
            prev = None
            for t in ticks:
                rewards[t["reward"]] += 1
                states = [a[2] for a in t["agents"]]
                if states[0] == PICKUP:
                    c["learner_pickup_ticks"] += 1
                    if prev is not None and prev[0] == PICKUP:
                        # BUG-18: heading None, so update() returned early and PICKUP stayed.
                        c["learner_pickup_repeated_bug18"] += 1
                if states[0] == DELIVERY:
                    c["learner_delivery_ticks"] += 1
                c["coagent_pickup_ticks"] += sum(1 for s in states[1:] if s == PICKUP)
                c["coagent_delivery_ticks"] += sum(1 for s in states[1:] if s == DELIVERY)
                if prev is not None:
                    c["coagent_crashes"] += sum(
                        1
                        for p, s in zip(prev[1:], states[1:])
                        if p not in (DESTROYED, INACTIVE) and s in (DESTROYED, INACTIVE)
                    )
                x, y = t["agents"][0][0], t["agents"][0][1]
                left, up = t["state1"][12], t["state1"][14]
                if x >= 0 and (left > x or up > y):
                    c["bug5_wrapped_sensor_ticks"] += 1
                prev = states
            last = ticks[-1]["agents"][0] if ticks else None
            if last and last[2] == DESTROYED:
                c["learner_destroyed"] += 1
    return c, rewards


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    total = Counter()
    for p in sys.argv[1:]:
        c, r = summarize(p)
        total.update(c)
        print(p)
        print("  " + " ".join(f"{k} {v}" for k, v in sorted(c.items())))
        print("  rewards " + " ".join(f"{k}:{v}" for k, v in sorted(r.items())))
    if len(sys.argv) > 2:
        print("total  " + " ".join(f"{k} {v}" for k, v in sorted(total.items())))


if __name__ == "__main__":
    main()
