#!/usr/bin/env python3
"""The original Deep Warehouse's speed, measured the way spec §23 did.

One Environment built the library's way (a plain Agent as the learner, taxis-1 ManhattanAgents,
spec §13), RandomSpawnStrategy, seed-555 delivery points, tps 1 (or --tps), constant control.
A step is: the learner presses a uniform random action 0..4 (this runner's own RNG), then
`Environment.update()`, then experiment_3 `Reward0` of the learner; when it says terminal the
runner calls `Environment.reset()` (the original's own, so co-agents keep their tasks, BUG-7),
and that reset is inside the timed loop. Building the Environment is not timed. No observation
is built unless --obs state1 asks for it, and nothing is rendered (as headless use would).

Prints `steps_per_s <float>` on stdout (plus `#` lines). It must never change the original.
"""

import argparse
import os
import random
import sys
import time

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import orig  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--width", type=int, default=11)
    ap.add_argument("--height", type=int, default=11)
    ap.add_argument("--taxis", type=int, default=10, help="in total, the learner included")
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tps", type=int, default=1)
    ap.add_argument("--obs", choices=["none", "state1"], default="none")
    ap.add_argument(
        "--detail",
        action="store_true",
        help="also count live taxis per tick (costs a little time) for a taxi_updates_per_s line",
    )
    ap.add_argument("--orig", help="the original's source tree (default $WAREHOUSE_ORIG or /tmp/whpeer/orig)")
    args = ap.parse_args()
    for name in ("width", "height", "taxis", "steps", "tps"):
        if getattr(args, name) < 1:
            ap.error(f"--{name} must be at least 1")

    o = orig.load(args.orig)
    random.seed(args.seed)
    numpy.random.seed(args.seed)
    env = orig.build(o, args.width, args.height, args.tps)
    orig.add_coagents(o, env, args.taxis)
    learner = env.agents[0]
    rng = random.Random(args.seed * 7919 + 13)
    obs = o.State1(env) if args.obs == "state1" else None
    reward0 = o.Reward0

    immobile = (o.Agent.DESTROYED, o.Agent.INACTIVE)
    agents = env.agents.agents
    detail = args.detail
    resets = 0
    reset_s = 0.0
    live = 0
    clock = time.perf_counter
    t0 = clock()
    for _ in range(args.steps):
        if detail:
            live += sum(1 for a in agents if a.state not in immobile)
        learner.do_action(rng.randrange(5))
        env.update()
        if obs is not None:
            obs.generate(learner)
        _, terminal = reward0(learner)
        if terminal:
            r0 = clock()
            env.reset()
            reset_s += clock() - r0
            resets += 1
    dt = clock() - t0
    print(
        f"# original {args.width}x{args.height} taxis {args.taxis} tps {args.tps} steps {args.steps} "
        f"resets {resets} seconds {dt:.3f} of which resets {reset_s:.3f} obs {args.obs}"
    )
    print(f"# steps_per_s_without_resets {args.steps / (dt - reset_s):.1f}")
    if detail:
        print(f"# live_taxis_per_step {live / args.steps:.2f} "
              f"taxi_updates_per_s_without_resets {live / (dt - reset_s):.1f}")
    print(f"steps_per_s {args.steps / dt:.1f}")


if __name__ == "__main__":
    main()
