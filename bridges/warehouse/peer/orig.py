"""Loads the original Deep Warehouse (cair/deep-warehouse) unmodified, for record.py and measure.py.

This module owns two things only: finding the original's source tree (`--orig DIR`, else
`$WAREHOUSE_ORIG`, else /tmp/whpeer/orig, as setup.sh leaves it) and a do-nothing stand-in
for pygame. The original imports pygame at module level (`deep_logistics/agent.py:1`,
`graphics.py:1-2`) and always builds its renderer, even headless (spec §18), so the stand-in
is written into a fresh temporary directory that goes first on `sys.path`. It must never
change a line of the original: everything here wraps or observes from outside.
"""

import os
import sys
import tempfile

DEFAULT_ORIG = "/tmp/whpeer/orig"

# Everything deep_logistics touches in pygame: Rect(...).inflate, Surface(...).fill/.blit,
# display.init/set_mode/update/flip, event.get and the key constants InputAgent reads.
PYGAME_STANDIN = '''"""Do-nothing pygame stand-in, written by bot-host's warehouse peer (not pygame)."""
KEYDOWN = 2
K_LEFT, K_RIGHT, K_UP, K_DOWN, K_KP_ENTER = 276, 275, 273, 274, 271


class Rect:
    def __init__(self, *args):
        self.args = args

    def inflate(self, dx, dy):
        return self


class Surface:
    def __init__(self, *args, **kwargs):
        pass

    def fill(self, *args, **kwargs):
        return None

    def blit(self, *args, **kwargs):
        return None


class _Display:
    def init(self):
        pass

    def set_mode(self, *args, **kwargs):
        return Surface()

    def update(self, *args, **kwargs):
        pass

    def flip(self):
        pass


class _Event:
    def get(self):
        return []


display = _Display()
event = _Event()
'''


def orig_dir(arg=None):
    """The original's source tree: the argument, $WAREHOUSE_ORIG, or the setup.sh default."""
    d = arg or os.environ.get("WAREHOUSE_ORIG") or DEFAULT_ORIG
    if not os.path.isfile(os.path.join(d, "deep_logistics", "environment.py")):
        sys.exit(
            f"orig.py: no deep_logistics/environment.py under {d!r}: run "
            "bridges/warehouse/peer/setup.sh SNAPSHOT first, or pass --orig DIR / set WAREHOUSE_ORIG"
        )
    if not os.path.isfile(
        os.path.join(d, "experiments", "experiment_3", "state_representations.py")
    ):
        sys.exit(f"orig.py: {d!r} lacks experiments/experiment_3/state_representations.py")
    return d


def load(arg=None):
    """Imports the original and returns a namespace of the classes the peer drives."""
    d = orig_dir(arg)
    stub = tempfile.mkdtemp(prefix="whpeer-pygame-")
    os.makedirs(os.path.join(stub, "pygame"))
    with open(os.path.join(stub, "pygame", "__init__.py"), "w") as f:
        f.write(PYGAME_STANDIN)
    sys.path[:0] = [stub, d]

    import warnings

    # numpy 1.23 warns once about np.object (grid.py:12, BUG-23); it still works.
    warnings.filterwarnings("ignore", category=DeprecationWarning)

    import numpy
    from deep_logistics import environment, agent, scheduler, spawn_strategy
    from experiments.experiment_3 import state_representations, reward_functions

    if tuple(int(p) for p in numpy.__version__.split(".")[:2]) >= (1, 24):
        sys.exit(f"orig.py: numpy {numpy.__version__} lacks np.object; the original needs numpy < 1.24")

    class Orig:
        Environment = environment.Environment
        Agent = agent.Agent
        ManhattanAgent = agent.ManhattanAgent
        OnDemandScheduler = scheduler.OnDemandScheduler
        RandomSpawnStrategy = spawn_strategy.RandomSpawnStrategy
        LocationSpawnStrategy = spawn_strategy.LocationSpawnStrategy
        State1 = state_representations.State1
        Reward0 = staticmethod(reward_functions.Reward0)
        path = d

    return Orig


def build(o, width, height, tps=1, control="constant", spawn="random"):
    """One Environment the library's way (spec §13): a plain Agent as taxi 0 (the learner),
    then taxis-1 ManhattanAgents added and deployed by a second reset."""
    strategy = {"random": o.RandomSpawnStrategy, "location": o.LocationSpawnStrategy}[spawn]
    env = o.Environment(
        height=height,
        width=width,
        depth=3,
        ups=None,
        ticks_per_second=tps,
        taxi_n=1,
        taxi_agent=o.Agent,
        taxi_respawn=False,
        taxi_control=control,
        scheduler=o.OnDemandScheduler,
        delivery_locations=None,
        spawn_strategy=strategy,
        graphics_render=False,
    )
    return env


def add_coagents(o, env, taxis):
    """The second half of the library's mixed team: add the heuristic taxis, then reset."""
    if taxis > 1:
        env.agents.add_agent(o.ManhattanAgent, n=taxis - 1)
    env.reset()
