#!/usr/bin/env python3
"""Replays recorded traces through the original itself, with its randomness scripted from the
trace, and reports every field that differs. It checks that a trace alone (set-up, spawn cells,
orders, learner actions) determines its episode, which is what the warehouse crate's lockstep
replay relies on; a difference here means record.py missed something, not that the Rust differs.

    python bridges/warehouse/peer/replay.py [--orig DIR] FILE.jsonl...

The spawn draw (`numpy.random.choice` in `Environment.deploy_agents`) returns the recorded cell
and `OnDemandScheduler.give_task` hands out the recorded order; both are replaced from outside,
for this process only. The original's files are not touched.
"""

import argparse
import json
import os
import sys

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import orig  # noqa: E402
from record import agent_row  # noqa: E402


class Script:
    """The trace's spawn cells and orders, consumed in the order the original asks for them."""

    def __init__(self):
        self.spawns = []
        self.orders = []
        self.errors = []

    def choice(self, cells):
        if not self.spawns:
            self.errors.append("a spawn draw with no recorded spawn left")
            return cells[0]
        x, y = self.spawns.pop(0)
        for c in cells:
            if c.x == x and c.y == y:
                return c
        self.errors.append(f"recorded spawn ({x},{y}) is not an available cell")
        return cells[0]


SCRIPT = Script()


def scripted_scheduler(o, scheduler_module):
    def give_task(self, agent):
        who = agent.environment.agents.agents.index(agent)
        if not SCRIPT.orders:
            SCRIPT.errors.append(f"agent {who} asked for an order with none recorded left")
            return
        a, x0, y0, x1, y1 = SCRIPT.orders.pop(0)
        if a != who:
            SCRIPT.errors.append(f"order for agent {a} recorded, agent {who} asked")
        order = scheduler_module.Order(self.environment, x0, y0, 0, x1, y1)
        agent.task = order
        order.agent = agent
        order.start()

    o.OnDemandScheduler.give_task = give_task


def replay(o, ep, max_report):
    s = ep["setup"]
    n = s["taxis"]
    diffs = []
    # The constructor's reset spawns taxi 0 once before the second reset redeploys everyone;
    # that first cell leaves no trace (despawn clears it), so it reuses taxi 0's recorded cell.
    SCRIPT.spawns = [ep["spawns"][0]] + [list(c) for c in ep["spawns"]]
    SCRIPT.orders = [list(r) for r in ep["reset_orders"]]
    SCRIPT.errors = []
    env = orig.build(o, s["width"], s["height"], s["tps"], s["control"], s["spawn"])
    dps = [[int(c.x), int(c.y)] for c in env.delivery_points.data]
    if dps != s["delivery_points"]:
        diffs.append(f"delivery points {dps} != recorded {s['delivery_points']}")
    orig.add_coagents(o, env, n)
    if SCRIPT.spawns or SCRIPT.orders:
        diffs.append(f"reset left {len(SCRIPT.spawns)} spawns, {len(SCRIPT.orders)} orders unused")
    learner = env.agents[0]
    state1 = o.State1(env)
    for k, t in enumerate(ep["ticks"]):
        SCRIPT.orders = [list(r) for r in t["orders"]]
        learner.do_action(t["action"])
        env.update()
        if SCRIPT.orders:
            diffs.append(f"tick {k}: {len(SCRIPT.orders)} recorded orders not asked for")
        reward, terminal = o.Reward0(learner)
        got = {
            "agents": [agent_row(a) for a in env.agents],
            "pickups": [int(a.total_pickups) for a in env.agents],
            "deliveries": [int(a.total_deliveries) for a in env.agents],
            "reward": reward,
            "terminal": bool(terminal),
            "state1": [float(v) for v in state1.generate(learner)],
        }
        for key, v in got.items():
            if v != t[key]:
                diffs.append(f"tick {k}: {key} {v} != recorded {t[key]}")
        for e in SCRIPT.errors:
            diffs.append(f"tick {k}: {e}")
        SCRIPT.errors = []
        if len(diffs) >= max_report:
            break
    return diffs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+")
    ap.add_argument("--orig")
    ap.add_argument("--max-report", type=int, default=5, help="differences shown per episode")
    args = ap.parse_args()
    o = orig.load(args.orig)
    from deep_logistics import scheduler

    numpy.random.choice = SCRIPT.choice
    scripted_scheduler(o, scheduler)
    episodes = ticks = bad = 0
    for path in args.files:
        with open(path) as f:
            for line_no, line in enumerate(f, 1):
                ep = json.loads(line)
                episodes += 1
                ticks += len(ep["ticks"])
                diffs = replay(o, ep, args.max_report)
                if diffs:
                    bad += 1
                    print(f"{path}:{line_no}: {len(diffs)} differences, first:")
                    for d in diffs[: args.max_report]:
                        print("   ", d)
    print(f"episodes {episodes} ticks {ticks} episodes_differing {bad}")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
