"""A stand-in SC2 API server for the sc2 bridge's tests (docs/sc2.md section 4).

It speaks genuine SC2 API bytes through Blizzard's generated message classes
(`s2clientprotocol` from PyPI) over `websockets`, on ws://127.0.0.1:PORT/sc2api, and simulates a
tiny game: Marines that walk to commanded points on a 64x64 map, a beacon (MoveToBeacon),
mineral shards (CollectMineralShards) or one stationary enemy (any other map). It keeps the
game's state machine, answers a request in the wrong state with error strings, and can act as
the AI Arena proxy (ladder mode) or misbehave on purpose (drop, malformed frame, silence).

Run: python sc2_test_server.py [--ladder --start-port S] [--fault drop|malformed|text|silent
--fault-on REQUEST --fault-at N] [--game-loops L] [--speed F] [--log FILE]
It prints "PORT <n>" on its first stdout line. Needs PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION=python.
"""

import argparse
import asyncio
import json
import math
import random
import sys
import time

from s2clientprotocol import common_pb2 as common
from s2clientprotocol import data_pb2 as data
from s2clientprotocol import raw_pb2 as raw
from s2clientprotocol import sc2api_pb2 as sc
from s2clientprotocol import spatial_pb2 as spatial
import websockets
from websockets.asyncio.server import serve

MAP = 64
LOOPS_PER_SECOND = 22.4
SPEED_PER_LOOP = 0.25
MARINE, BEACON, SHARD, ZERGLING = 48, 317, 1680, 105
MOVE_IDS, ATTACK_IDS = (16, 3794), (23, 3674)

STATUS = {
    "launched": sc.launched,
    "init_game": sc.init_game,
    "in_game": sc.in_game,
    "ended": sc.ended,
    "quit": sc.quit,
}


class Unit:
    def __init__(self, tag, unit_type, alliance, x, y):
        self.tag, self.unit_type, self.alliance = tag, unit_type, alliance
        self.x, self.y = x, y
        self.target = None
        self.attack = False


class Game:
    """The simulated match of one create_game/join_game."""

    def __init__(self, map_path, seed, computer, realtime, loops, speed):
        self.rng = random.Random(seed)
        self.map_path = map_path
        self.kind = ("beacon" if "MoveToBeacon" in map_path else
                     "shards" if "CollectMineralShards" in map_path else "melee")
        self.realtime, self.loops_limit, self.speed = realtime, loops, speed
        self.loop, self.score = 0, 0
        self.started = time.monotonic()
        self.units, self.next_tag = [], 1
        self.selection = set()
        self.result = None
        self.dead = []
        marines = 1 if self.kind == "beacon" else 2 if self.kind == "shards" else 3
        for i in range(marines):
            self.add(MARINE, 1, 10 + 4 * i, 32)
        if self.kind == "beacon":
            self.add(BEACON, 3, *self.free_spot())
        elif self.kind == "shards":
            for _ in range(6):
                self.add(SHARD, 3, *self.free_spot())
        if computer or self.kind == "melee":
            self.add(ZERGLING, 4, 50, 32)

    def add(self, unit_type, alliance, x, y):
        self.units.append(Unit(self.next_tag << 20, unit_type, alliance, float(x), float(y)))
        self.next_tag += 1

    def free_spot(self):
        return self.rng.randint(4, MAP - 5), self.rng.randint(4, MAP - 5)

    def own(self):
        return [u for u in self.units if u.alliance == 1]

    def advance(self, n):
        for _ in range(n):
            if self.result is not None:
                return
            self.loop += 1
            for u in self.own():
                if u.target is None:
                    continue
                dx, dy = u.target[0] - u.x, u.target[1] - u.y
                d = math.hypot(dx, dy)
                if d <= SPEED_PER_LOOP:
                    u.x, u.y = u.target
                    u.target = None
                else:
                    u.x += dx / d * SPEED_PER_LOOP
                    u.y += dy / d * SPEED_PER_LOOP
                for n_ in [v for v in self.units if v.alliance in (3, 4)]:
                    if math.hypot(n_.x - u.x, n_.y - u.y) < 1.5:
                        self.touch(n_)
            if self.loops_limit and self.loop >= self.loops_limit:
                self.result = "tie"

    def touch(self, n):
        if n.alliance == 3:
            self.score += 1
            n.x, n.y = self.free_spot()
        elif n.alliance == 4:
            self.units.remove(n)
            self.dead.append(n.tag)
            self.score += 10
            if not any(v.alliance == 4 for v in self.units):
                self.result = "victory"

    def catch_up(self):
        """Realtime: the game advances on its own at 22.4 * speed loops per second."""
        if self.realtime:
            want = int((time.monotonic() - self.started) * LOOPS_PER_SECOND * self.speed)
            if want > self.loop:
                self.advance(want - self.loop)


def to_world(res, x, y):
    return (x + 0.5) * MAP / res, MAP - (y + 0.5) * MAP / res


def to_cell(res, wx, wy):
    cx = min(res - 1, max(0, int(wx * res / MAP)))
    cy = min(res - 1, max(0, int((MAP - wy) * res / MAP)))
    return cx, cy


def image(res, bpp, values):
    """An ImageData from a dict {(x, y): value}."""
    size = common.Size2DI(x=res, y=res)
    if bpp == 1:
        buf = bytearray((res * res + 7) // 8)
        for (x, y), v in values.items():
            if v:
                i = y * res + x
                buf[i // 8] |= 0x80 >> (i % 8)
    else:
        width = bpp // 8
        buf = bytearray(res * res * width)
        for (x, y), v in values.items():
            i = (y * res + x) * width
            buf[i:i + width] = int(v).to_bytes(width, "little", signed=width > 1)
    return common.ImageData(bits_per_pixel=bpp, size=size, data=bytes(buf))


def full(res, value):
    return {(x, y): value for x in range(res) for y in range(res)}


class Server:
    def __init__(self, args):
        self.args = args
        self.status = "ladder_wait" if args.ladder else "launched"
        self.game = None
        self.options = None
        self.realtime = args.realtime
        self.counts = {}
        self.busy = False
        self.joined = False
        self.log = open(args.log, "a") if args.log else None
        self.stop = asyncio.Event()

    def note(self, **kw):
        if self.log:
            self.log.write(json.dumps(kw) + "\n")
            self.log.flush()

    def state(self):
        return "launched" if self.status == "ladder_wait" else self.status

    def reply(self, req_id, **kw):
        resp = sc.Response(id=req_id, status=STATUS[self.state()], **kw)
        return resp.SerializeToString()

    def refuse(self, req_id, message):
        resp = sc.Response(id=req_id, status=STATUS[self.state()], error=[message])
        return resp.SerializeToString()

    async def handler(self, ws):
        if ws.request.path != "/sc2api":
            await ws.close(1008, "unknown path")
            return
        if self.busy:
            await ws.close(1013, "Connection rejected. Is something else connected?")
            return
        self.busy = True
        try:
            async for message in ws:
                if isinstance(message, str):
                    await ws.close(1003, "binary Requests only")
                    return
                req = sc.Request()
                req.ParseFromString(message)
                name = req.WhichOneof("request")
                self.counts[name] = self.counts.get(name, 0) + 1
                self.note(request=name, id=req.id, state=self.state())
                a = self.args
                if a.fault and name == a.fault_on and self.counts[name] == a.fault_at:
                    self.note(fault=a.fault)
                    if a.fault == "drop":
                        ws.transport.abort()
                        return
                    if a.fault == "malformed":
                        await ws.send(b"\xff\xff\xff\xff")
                        continue
                    if a.fault == "text":
                        await ws.send("this is not a Response")
                        continue
                    if a.fault == "silent":
                        await asyncio.sleep(3600)
                        return
                try:
                    out = await self.answer(ws, req, name)
                except Exception as e:  # a server bug: report it to the client, keep serving
                    self.note(server_error=repr(e))
                    out = self.refuse(req.id, f"test server error in {name}: {e!r}")
                if out is None:
                    return
                await ws.send(out)
                if self.status == "quit":
                    self.stop.set()
                    return
        except websockets.exceptions.ConnectionClosed:
            pass
        finally:
            self.busy = False

    async def answer(self, ws, req, name):
        rid = req.id
        if self.args.ladder and not self.joined and name not in ("ping", "join_game", "quit"):
            # The proxy ends the game on any other request before join (UnexpectedRequest).
            self.note(violation="UnexpectedRequest", request=name)
            await ws.send(self.refuse(rid, "UnexpectedRequest: only ping, join_game and quit before joining"))
            await ws.close(1008, "UnexpectedRequest")
            return None
        handler = getattr(self, "on_" + name, None)
        if handler is None:
            return self.refuse(rid, f"{name}: not supported by the test server")
        if self.game is not None:
            self.game.catch_up()
            if self.game.result is not None and self.status == "in_game":
                self.status = "ended"
        return await handler(rid, getattr(req, name))

    async def on_ping(self, rid, _):
        return self.reply(rid, ping=sc.ResponsePing(
            game_version="4.10.0", data_version="B89B5D6FA7CBF6452E721311BFBC6CB2",
            data_build=75689, base_build=75689))

    async def on_create_game(self, rid, r):
        if self.args.ladder:
            self.note(violation="create_game in ladder mode")
            return self.refuse(rid, "create_game: the ladder manager has created the game")
        if self.status not in ("launched", "ended"):
            return self.refuse(rid, f"create_game: not valid in state {self.status}")
        E = sc.ResponseCreateGame
        if not r.HasField("local_map") or not r.local_map.map_path:
            return self.reply(rid, create_game=E(error=E.MissingMap, error_details="no map"))
        if not r.local_map.map_path.endswith(".SC2Map"):
            return self.reply(rid, create_game=E(error=E.InvalidMapPath,
                                                 error_details=r.local_map.map_path))
        if not r.player_setup:
            return self.reply(rid, create_game=E(error=E.MissingPlayerSetup))
        if r.player_setup[0].type != sc.Participant:
            return self.reply(rid, create_game=E(error=E.InvalidPlayerSetup))
        computer = any(p.type == sc.Computer for p in r.player_setup)
        self.realtime = r.realtime
        self.game = Game(r.local_map.map_path, r.random_seed, computer, r.realtime,
                         self.args.game_loops, self.args.speed)
        self.note(created=r.local_map.map_path, realtime=r.realtime, computer=computer,
                  seed=r.random_seed)
        self.status = "init_game"
        return self.reply(rid, create_game=E())

    async def on_join_game(self, rid, r):
        E = sc.ResponseJoinGame
        if self.status == "ladder_wait":
            s = self.args.start_port
            ports_ok = (r.server_ports.game_port == s + 2 and r.server_ports.base_port == s + 3
                        and len(r.client_ports) == 1 and r.client_ports[0].game_port == s + 4
                        and r.client_ports[0].base_port == s + 5)
            if not ports_ok:
                return self.reply(rid, join_game=E(error=E.MissingPorts,
                                                   error_details="ports not from StartPort"))
            self.game = Game("mini_games/MoveToBeacon.SC2Map", 7, True, self.realtime,
                             self.args.game_loops, self.args.speed)
        elif self.status != "init_game":
            return self.refuse(rid, f"join_game: not valid in state {self.status}")
        if not r.HasField("race"):
            return self.reply(rid, join_game=E(error=E.MissingParticipation))
        if not r.HasField("options"):
            return self.reply(rid, join_game=E(error=E.MissingOptions))
        self.options = r.options
        self.joined = True
        self.status = "in_game"
        self.note(joined=True, raw=r.options.raw, features=r.options.HasField("feature_layer"))
        return self.reply(rid, join_game=E(player_id=1))

    def in_game_only(self, name, also_ended=True):
        ok = ("in_game", "ended") if also_ended else ("in_game",)
        if self.status not in ok:
            return f"{name}: not valid in state {self.status}"
        return None

    async def on_game_info(self, rid, _):
        bad = self.in_game_only("game_info")
        if bad:
            return self.refuse(rid, bad)
        sr = raw.StartRaw(
            map_size=common.Size2DI(x=MAP, y=MAP),
            pathing_grid=image(MAP, 1, full(MAP, 1)),
            terrain_height=image(MAP, 8, full(MAP, 128)),
            placement_grid=image(MAP, 1, full(MAP, 1)),
            playable_area=common.RectangleI(p0=common.PointI(x=0, y=0),
                                            p1=common.PointI(x=MAP, y=MAP)),
            start_locations=[common.Point2D(x=10, y=32)])
        info = sc.ResponseGameInfo(
            map_name=self.game.map_path, local_map_path=self.game.map_path,
            player_info=[sc.PlayerInfo(player_id=1, type=sc.Participant, race_requested=common.Terran),
                         sc.PlayerInfo(player_id=2, type=sc.Computer, race_requested=common.Random)],
            start_raw=sr, options=self.options)
        return self.reply(rid, game_info=info)

    async def on_data(self, rid, _):
        bad = self.in_game_only("data")
        if bad:
            return self.refuse(rid, bad)
        units = [data.UnitTypeData(unit_id=MARINE, name="Marine", attributes=[data.Light, data.Biological]),
                 data.UnitTypeData(unit_id=45, name="SCV", attributes=[data.Light, data.Mechanical]),
                 data.UnitTypeData(unit_id=18, name="CommandCenter", attributes=[data.Structure]),
                 data.UnitTypeData(unit_id=ZERGLING, name="Zergling", attributes=[data.Light]),
                 data.UnitTypeData(unit_id=BEACON, name="Beacon"),
                 data.UnitTypeData(unit_id=SHARD, name="MineralShard")]
        return self.reply(rid, data=sc.ResponseData(units=units))

    async def on_observation(self, rid, r):
        bad = self.in_game_only("observation")
        if bad:
            return self.refuse(rid, bad)
        g = self.game
        if self.realtime and r.game_loop:
            while g.loop < r.game_loop and g.result is None:
                await asyncio.sleep(0.005)
                g.catch_up()
            if g.result is not None:
                self.status = "ended"
        return self.reply(rid, observation=self.observe())

    def observe(self):
        g, o = self.game, self.options
        obs = sc.Observation(game_loop=g.loop)
        army = len(g.own())
        obs.player_common.CopyFrom(sc.PlayerCommon(
            player_id=1, minerals=50, vespene=0, food_cap=15, food_used=army, army_count=army))
        obs.score.score_type = 1
        obs.score.score = g.score
        if g.selection:
            obs.abilities.extend([common.AvailableAbility(ability_id=16),
                                  common.AvailableAbility(ability_id=23)])
        if o.raw:
            for u in g.units:
                obs.raw_data.units.append(raw.Unit(
                    tag=u.tag, unit_type=u.unit_type, alliance=u.alliance,
                    owner=1 if u.alliance == 1 else 16 if u.alliance == 3 else 2,
                    pos=common.Point(x=u.x, y=u.y, z=0), radius=0.5, health=45,
                    health_max=45, is_selected=u.tag in g.selection, display_type=1))
            obs.raw_data.event.dead_units.extend(g.dead)
            g.dead = []
        if o.HasField("feature_layer"):
            res = o.feature_layer.resolution.x
            mres = o.feature_layer.minimap_resolution.x
            for layers, n, minimap in ((obs.feature_layer_data.renders, res, False),
                                       (obs.feature_layer_data.minimap_renders, mres, True)):
                rel, sel, ut = {}, {}, {}
                for u in g.units:
                    cx, cy = to_cell(n, u.x, u.y)
                    for dx in (-1, 0, 1):
                        for dy in (-1, 0, 1):
                            p = (min(n - 1, max(0, cx + dx)), min(n - 1, max(0, cy + dy)))
                            rel[p] = u.alliance
                            ut[p] = u.unit_type
                            if u.tag in g.selection:
                                sel[p] = 1
                layers.player_relative.CopyFrom(image(n, 8, rel))
                layers.selected.CopyFrom(image(n, 1, sel))
                layers.visibility_map.CopyFrom(image(n, 8, full(n, 2)))
                if minimap:
                    layers.camera.CopyFrom(image(n, 1, full(n, 1)))
                else:
                    layers.unit_type.CopyFrom(image(n, 32, ut))
                    layers.unit_hit_points_ratio.CopyFrom(image(n, 8, {p: 255 for p in rel}))
                    layers.unit_density.CopyFrom(image(n, 8, {p: 1 for p in rel}))
        resp = sc.ResponseObservation(observation=obs)
        if g.result is not None:
            ours = {"victory": sc.Victory, "tie": sc.Tie}[g.result]
            theirs = {"victory": sc.Defeat, "tie": sc.Tie}[g.result]
            resp.player_result.extend([sc.PlayerResult(player_id=1, result=ours),
                                       sc.PlayerResult(player_id=2, result=theirs)])
        return resp

    async def on_action(self, rid, r):
        bad = self.in_game_only("action", also_ended=False)
        if bad:
            return self.refuse(rid, bad)
        results = [self.apply(a) for a in r.actions]
        return self.reply(rid, action=sc.ResponseAction(result=results))

    def apply(self, a):
        g = self.game
        res = self.options.feature_layer.resolution.x if self.options.HasField("feature_layer") else MAP
        own = {u.tag: u for u in g.own()}

        def order(tags, ability, wx, wy):
            if not (ability in MOVE_IDS or ability in ATTACK_IDS):
                return 214  # Error: not supported
            moved = 0
            for t in tags:
                if t in own:
                    own[t].target = (min(MAP, max(0.0, wx)), min(MAP, max(0.0, wy)))
                    moved += 1
            return 1 if moved else 214

        if a.HasField("action_raw") and a.action_raw.HasField("unit_command"):
            c = a.action_raw.unit_command
            return order(c.unit_tags, c.ability_id, c.target_world_space_pos.x, c.target_world_space_pos.y)
        if a.HasField("action_ui") and a.action_ui.HasField("select_army"):
            g.selection = set(own)
            return 1
        if a.HasField("action_feature_layer"):
            s = a.action_feature_layer
            if s.HasField("unit_command"):
                c = s.unit_command
                wx, wy = to_world(res, c.target_screen_coord.x, c.target_screen_coord.y)
                return order(g.selection, c.ability_id, wx, wy)
            if s.HasField("unit_selection_point"):
                wx, wy = to_world(res, s.unit_selection_point.selection_screen_coord.x,
                                  s.unit_selection_point.selection_screen_coord.y)
                near = [u for u in own.values() if math.hypot(u.x - wx, u.y - wy) < 2.5]
                g.selection = {min(near, key=lambda u: math.hypot(u.x - wx, u.y - wy)).tag} if near else set()
                return 1
            if s.HasField("unit_selection_rect"):
                g.selection = set()
                for rect in s.unit_selection_rect.selection_screen_coord:
                    x0, y0 = to_world(res, rect.p0.x, rect.p1.y)
                    x1, y1 = to_world(res, rect.p1.x, rect.p0.y)
                    for u in own.values():
                        if x0 - 1 <= u.x <= x1 + 1 and y0 - 1 <= u.y <= y1 + 1:
                            g.selection.add(u.tag)
                return 1
        return 214

    async def on_step(self, rid, r):
        bad = self.in_game_only("step", also_ended=False)
        if bad:
            return self.refuse(rid, bad)
        if self.realtime:
            return self.refuse(rid, "step: not valid in realtime mode")
        self.game.advance(max(1, r.count))
        if self.game.result is not None:
            self.status = "ended"
        return self.reply(rid, step=sc.ResponseStep(simulation_loop=self.game.loop))

    async def on_leave_game(self, rid, _):
        if self.args.ladder:
            self.note(surrender="leave_game")
        if self.status != "in_game":
            return self.refuse(rid, f"leave_game: not valid in state {self.status}")
        self.status = "launched"
        return self.reply(rid, leave_game=sc.ResponseLeaveGame())

    async def on_quit(self, rid, _):
        if self.args.ladder:
            self.note(surrender="quit")
        self.status = "quit"
        return self.reply(rid, quit=sc.ResponseQuit())

    async def on_save_replay(self, rid, _):
        bad = self.in_game_only("save_replay")
        if bad:
            return self.refuse(rid, bad)
        return self.reply(rid, save_replay=sc.ResponseSaveReplay(data=b"SC2Replay(test server)"))

    async def on_restart_game(self, rid, _):
        if self.status != "ended":
            return self.refuse(rid, f"restart_game: not valid in state {self.status}")
        g = self.game
        self.game = Game(g.map_path, 1, False, g.realtime, self.args.game_loops, self.args.speed)
        self.status = "in_game"
        return self.reply(rid, restart_game=sc.ResponseRestartGame())

    async def on_debug(self, rid, _):
        if self.args.ladder:
            return self.reply(rid, debug=sc.ResponseDebug())  # swallowed (DISABLE_DEBUG)
        return self.reply(rid, debug=sc.ResponseDebug())


async def main():
    p = argparse.ArgumentParser()
    p.add_argument("--port", type=int, default=0)
    p.add_argument("--ladder", action="store_true")
    p.add_argument("--start-port", type=int, default=0)
    p.add_argument("--realtime", action="store_true", help="ladder game runs in realtime")
    p.add_argument("--fault", choices=["drop", "malformed", "text", "silent"])
    p.add_argument("--fault-on", default="observation")
    p.add_argument("--fault-at", type=int, default=3)
    p.add_argument("--game-loops", type=int, default=240)
    p.add_argument("--speed", type=float, default=1.0, help="realtime speed-up factor")
    p.add_argument("--log")
    args = p.parse_args()
    server = Server(args)
    async with serve(server.handler, "127.0.0.1", args.port, max_size=None) as s:
        port = s.sockets[0].getsockname()[1]
        print(f"PORT {port}", flush=True)
        await server.stop.wait()
        await asyncio.sleep(0.05)


if __name__ == "__main__":
    asyncio.run(main())
