#!/usr/bin/env python3
"""Records lockstep traces from the original Deep Warehouse (one episode per JSON line).

Each episode builds a fresh Environment (spec §13: a plain Agent as taxi 0, then taxis-1
ManhattanAgents added, then reset), after seeding Python's `random` and `numpy.random` with the
episode's seed, so the original's three unseeded streams (§19) replay. The learner's actions
come from this runner's own `random.Random`, never from the global streams the original draws
from. Spawn cells and orders are captured by wrapping `Agent.spawn` and
`OnDemandScheduler.give_task` from outside; the original's files are not touched.

The format is fixed by bridges/warehouse/peer/README.md (and the warehouse crate's lockstep
module reads it). This runner must never change what the original does: it only observes.
"""

import argparse
import json
import os
import random
import sys

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import orig  # noqa: E402


class Log:
    """What the wrapped original methods saw: spawn cells and handed-out orders, in call order."""

    def __init__(self):
        self.spawns = []
        self.orders = []

    @staticmethod
    def idx(agent):
        # Insertion order in the Environment's AgentStore is the trace's agent number.
        return agent.environment.agents.agents.index(agent)


LOG = Log()


def instrument(o):
    """Wraps Agent.spawn and OnDemandScheduler.give_task to log their calls, then calls them."""
    spawn = o.Agent.spawn
    give = o.OnDemandScheduler.give_task

    def logged_spawn(self, spawn_point):
        spawn(self, spawn_point)
        LOG.spawns.append((LOG.idx(self), int(spawn_point.x), int(spawn_point.y)))

    def logged_give(self, agent):
        give(self, agent)
        t = agent.task
        LOG.orders.append([LOG.idx(agent), int(t.x_0), int(t.y_0), int(t.x_1), int(t.y_1)])

    o.Agent.spawn = logged_spawn
    o.OnDemandScheduler.give_task = logged_give


def agent_row(a):
    c = a.cell
    x, y = (int(c.x), int(c.y)) if c is not None else (-1, -1)
    heading = -1 if a.action is None else int(a.action)
    task = 1 if a.task else 0
    picked = 1 if a.task and a.task.has_picked_up else 0
    return [x, y, int(a.state), heading, float(a.action_intensity), task, picked]


class Learner:
    """The learner's policy, on its own RNG.

    uniform: each action 0..4 with probability 1/5.
    keep:    with probability p press the current heading (once one is set), else uniform.
    seek:    with probability p the Manhattan move towards its own target, else uniform.
    Any of them can start with --noop-ticks NOOPs (a taxi spawned on its own pickup cell then
    shows BUG-18: PICKUP and +1 on every one of them).
    """

    def __init__(self, policy, p, seed, noop_ticks=0):
        self.policy = policy
        self.p = p
        self.rng = random.Random(seed)
        self.noop_left = noop_ticks

    def act(self, a):
        if self.noop_left > 0:
            self.noop_left -= 1
            return 4
        if self.policy == "keep" and a.action is not None and self.rng.random() < self.p:
            return int(a.action)
        if self.policy == "seek" and a.task and a.cell is not None and self.rng.random() < self.p:
            t = a.task.get_coordinates()
            dx, dy = a.cell.x - t.x, a.cell.y - t.y
            if dx != 0:
                return 0 if dx > 0 else 1
            if dy != 0:
                return 2 if dy > 0 else 3
            return 4
        return self.rng.randrange(5)


def episode(o, args, seed):
    random.seed(seed)
    numpy.random.seed(seed)
    LOG.orders.clear()
    env = orig.build(o, args.width, args.height, args.tps, args.control, args.spawn)
    learner_agent = env.agents[0]
    # The constructor's reset spawned taxi 0 and gave it an order. The second reset redeploys
    # every taxi but keeps that order (BUG-7), so the trace keeps it as the first reset order
    # and takes the spawn cells from the second reset only.
    LOG.spawns.clear()
    orig.add_coagents(o, env, args.taxis)
    assert [s[0] for s in LOG.spawns] == list(range(args.taxis)), "deployment is in insertion order"
    reset_orders = list(LOG.orders)
    assert sorted(r[0] for r in reset_orders) == list(range(args.taxis)), reset_orders

    state1 = o.State1(env)
    learner = Learner(args.policy, args.keep_prob, seed * 7919 + 13, args.noop_ticks)
    ticks = []
    for _ in range(args.max_ticks):
        a = learner.act(learner_agent)
        learner_agent.do_action(a)
        LOG.orders.clear()
        env.update()
        reward, terminal = o.Reward0(learner_agent)
        ticks.append(
            {
                "action": a,
                "orders": list(LOG.orders),
                "agents": [agent_row(x) for x in env.agents],
                "pickups": [int(x.total_pickups) for x in env.agents],
                "deliveries": [int(x.total_deliveries) for x in env.agents],
                "reward": reward,
                "terminal": bool(terminal),
                "state1": [float(v) for v in state1.generate(learner_agent)],
            }
        )
        if terminal:
            break

    setup = {
        "width": args.width,
        "height": args.height,
        "taxis": args.taxis,
        "tps": args.tps,
        "control": args.control,
        "spawn": args.spawn,
        "delivery_points": [[int(c.x), int(c.y)] for c in env.delivery_points.data],
    }
    return {
        "setup": setup,
        "spawns": [[x, y] for _, x, y in LOG.spawns],
        "reset_orders": reset_orders,
        "ticks": ticks,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--width", type=int, default=11)
    ap.add_argument("--height", type=int, default=11)
    ap.add_argument("--taxis", type=int, default=10, help="in total, the learner included")
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--max-ticks", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1, help="episode e uses seed + e")
    ap.add_argument("--policy", choices=["uniform", "keep", "seek"], default="uniform")
    ap.add_argument("--keep-prob", type=float, default=0.8, help="p of the keep and seek policies")
    ap.add_argument("--noop-ticks", type=int, default=0, help="the learner presses NOOP first, K ticks")
    ap.add_argument("--seeds", help="comma-separated episode seeds (instead of --seed and --episodes)")
    ap.add_argument("--tps", type=int, default=1)
    ap.add_argument("--control", choices=["constant", "constant_acceleration"], default="constant")
    ap.add_argument("--spawn", choices=["random", "location"], default="random")
    ap.add_argument("--orig", help="the original's source tree (default $WAREHOUSE_ORIG or /tmp/whpeer/orig)")
    ap.add_argument("--out", default="-", help="JSON Lines file (default stdout)")
    args = ap.parse_args()
    for name in ("width", "height", "taxis", "episodes", "max_ticks", "tps"):
        if getattr(args, name) < 1:
            ap.error(f"--{name.replace('_', '-')} must be at least 1")

    if args.seeds:
        try:
            seeds = [int(v) for v in args.seeds.split(",")]
        except ValueError:
            ap.error(f"--seeds {args.seeds!r} is not a comma-separated list of integers")
        args.episodes = len(seeds)
    else:
        seeds = [args.seed + e for e in range(args.episodes)]
    o = orig.load(args.orig)
    instrument(o)
    out = sys.stdout if args.out == "-" else open(args.out, "w")
    n_ticks = 0
    n_term = 0
    for seed in seeds:
        ep = episode(o, args, seed)
        n_ticks += len(ep["ticks"])
        n_term += 1 if ep["ticks"] and ep["ticks"][-1]["terminal"] else 0
        out.write(json.dumps(ep, separators=(",", ":")) + "\n")
    if out is not sys.stdout:
        out.close()
    print(
        f"# episodes {args.episodes} ticks {n_ticks} terminal {n_term} -> {args.out}",
        file=sys.stderr,
    )


if __name__ == "__main__":
    main()
