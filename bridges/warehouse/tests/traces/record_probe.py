# Records episodes of the Python original (cair/deep-warehouse@93cb732) in the lockstep trace
# format of bridges/warehouse/README.md. Our own probe, run outside the repo:
#   git --git-dir=<mirror> archive HEAD deep_logistics experiments/experiment_3 | tar -x -C DIR
#   mkdir DIR/stub/pygame; a do-nothing pygame stand-in as DIR/stub/pygame/__init__.py
#     (a module __getattr__ returning an object that accepts any attribute or call)
#   python3.11 -m venv venv && venv/bin/pip install numpy==1.23.5
#   cd DIR && venv/bin/python record_probe.py probe.jsonl 20 && venv/bin/python record_probe.py more probe2.jsonl 15
# probe-original.jsonl is lines 1, 2, 21, 22, 41, 61, 62, 81, 82 of probe.jsonl and 1, 16, 31, 46,
# 61, 76 of probe2.jsonl, episodes longer than 150 ticks cut to 150 (80 with 50+ taxis), written
# with compact separators. Agent 0 keeps the order the constructor's reset gave it (BUG-7), so
# it is listed first in reset_orders, where task_assignment would have handed it out.
import json, random, sys
import numpy as np
sys.path.insert(0, "stub"); sys.path.insert(0, ".")
from deep_logistics.environment import Environment
from deep_logistics.agent import Agent, ManhattanAgent
from deep_logistics.spawn_strategy import RandomSpawnStrategy, LocationSpawnStrategy
from deep_logistics import scheduler as sch
from experiments.experiment_3.state_representations import State1
from experiments.experiment_3.reward_functions import Reward0

LOG = []
orig_give = sch.OnDemandScheduler.give_task
def give(self, agent):
    orig_give(self, agent)
    t = agent.task
    LOG.append([self.environment.agents.agents.index(agent), t.x_0, t.y_0, t.x_1, t.y_1])
sch.OnDemandScheduler.give_task = give
SP = []
orig_spawn = Agent.spawn
def spawn(self, cell):
    SP.append([cell.x, cell.y]); orig_spawn(self, cell)
Agent.spawn = spawn

def row(a):
    c = a.cell
    return [c.x if c else -1, c.y if c else -1, a.state, -1 if a.action is None else a.action,
            float(a.action_intensity), 1 if a.task else 0, 1 if (a.task and a.task.has_picked_up) else 0]

def episode(w, h, n, seed, max_ticks, spawn="random", control="constant", tps=1, noop=0.0):
    random.seed(seed); np.random.seed(seed)
    env = Environment(height=h, width=w, depth=3, ticks_per_second=tps, taxi_n=1, taxi_agent=Agent,
                      taxi_control=control,
                      spawn_strategy=RandomSpawnStrategy if spawn == "random" else LocationSpawnStrategy)
    env.agents.add_agent(ManhattanAgent, n=n - 1)
    del LOG[:]; del SP[:]
    env.reset()
    kept = env.agents[0].task  # BUG-7: agent 0 keeps the constructor's order (fresh, not picked up)
    reset_orders = ([[0, kept.x_0, kept.y_0, kept.x_1, kept.y_1]] if kept and not any(o[0] == 0 for o in LOG) else []) + LOG[:]
    spawns = SP[:]
    s1 = State1(env)
    act = random.Random(seed + 99)
    ticks = []
    for _ in range(max_ticks):
        del LOG[:]
        a = 4 if act.random() < noop else act.randint(0, 4)
        env.agents[0].do_action(a)
        env.update()
        r, term = Reward0(env.agents[0])
        ticks.append({"action": a, "orders": LOG[:], "agents": [row(x) for x in env.agents],
                      "pickups": [x.total_pickups for x in env.agents],
                      "deliveries": [x.total_deliveries for x in env.agents],
                      "reward": r, "terminal": term, "state1": [float(v) for v in s1.generate(env.agents[0])]})
        if term: break
    pts = [[c.x, c.y] for c in env.delivery_points.data]
    return {"setup": {"width": w, "height": h, "taxis": n, "tps": tps, "control": control, "spawn": spawn,
                      "delivery_points": pts}, "spawns": spawns, "reset_orders": reset_orders, "ticks": ticks}

def main2(out, n_seeds):
    with open(out, "w") as f:
        for (w, n, tps, control, noop) in [(11, 10, 10, "constant", 0.2), (22, 50, 1, "constant", 0.9),
                                           (41, 100, 1, "constant", 0.9), (11, 11, 1, "constant_acceleration", 0.9),
                                           (5, 2, 1, "constant", 0.95), (41, 30, 10, "constant_acceleration", 0.5)]:
            for seed in range(n_seeds):
                f.write(json.dumps(episode(w, w, n, 1000 + seed, 600, "random", control, tps, noop)) + "\n")

if __name__ == "__main__" and sys.argv[1] == "more":
    main2(sys.argv[2], int(sys.argv[3]))
elif __name__ == "__main__":
    out = sys.argv[1]
    with open(out, "w") as f:
        for (w, n, spawn, control) in [(11, 10, "random", "constant"), (22, 50, "random", "constant"),
                                       (41, 100, "random", "constant"), (11, 3, "location", "constant"),
                                       (11, 10, "random", "constant_acceleration")]:
            for seed in range(int(sys.argv[2]) if len(sys.argv) > 2 else 20):
                f.write(json.dumps(episode(w, w, n, seed, 300, spawn, control)) + "\n")
