// drts-peer: plays one game on the original Deep RTS C++ core (cair/deep-rts) and prints its
// state every K ticks, unit by unit, in the text format that bot-host's `deeprts::lockstep`
// prints for its own engine (README.md in this folder). bot-host code; it links the
// original's core unchanged.
//
//   drts-peer MAP TICKS K SEED MODE [key=value ...]
//
// MODE is `random:E` (every E ticks each player draws an action id 1..16 from the seeded
// action stream, NoAction otherwise) or `script:FILE` (lines `TICK PLAYER ACTION`, `#`
// comments). Keys: players=N (2) and the config flags of bot-host's GameConfig, named as
// there (tick_modifier, instant_town_hall, ..., yield_modifier sets all three of the
// original's yield modifiers). The config starts from the original's Config::defaults().
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <effolkronium/random.hpp>
#include <nlohmann/json.hpp>

#include "Config.h"
#include "Game.h"
#include "Player.h"
#include "unit/Unit.h"

using namespace DeepRTS;

namespace {

// The action stream: SplitMix64, as the damage-roll stub and bot-host's lockstep module.
struct Stream {
    std::uint64_t s;
    std::uint64_t next() {
        std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
};

// Seed of the action stream of a game with seed `seed` (the damage rolls use `seed` itself).
const std::uint64_t ACTION_SALT = 0xD1B54A32D192ED03ull;

[[noreturn]] void die(const std::string &msg) {
    std::cerr << "drts-peer: " << msg << std::endl;
    std::exit(2);
}

bool flag(const std::string &k, const std::string &v) {
    if (v == "1" || v == "true") return true;
    if (v == "0" || v == "false") return false;
    die(k + "=" + v + ": expected 0/1/true/false");
}

long num(const std::string &k, const std::string &v) {
    char *end = nullptr;
    long n = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end) die(k + "=" + v + ": expected an integer");
    return n;
}

void print_state(Game &g) {
    std::printf("tick %llu terminal %d\n", (unsigned long long)g.getTicks(), g.terminal ? 1 : 0);
    for (auto &p : g.players) {
        std::printf(
            "player %d gold %d lumber %d stone %d food %d food_used %d units %d sel %d state %d "
            "gathered %d %d %d damage %d %d created %d score %.1f\n",
            p.getId(), p.gold, p.lumber, p.stone, p.food, p.foodConsumption, p.getUnitCount(),
            p.getTargetedUnitID(), p.getState() == Constants::PlayerState::Defeat ? 1 : 0,
            p.sGatheredGold, p.sGatheredLumber, p.sGatheredStone, p.sDamageDone, p.sDamageTaken,
            p.sUnitsCreated, p.getScore());
    }
    for (auto &u : g.units) {
        if (u.removedFromGame) continue;
        int x = u.tile ? u.tile->x : -1;
        int y = u.tile ? u.tile->y : -1;
        std::printf("unit %d owner %d type %d x %d y %d hp %d state %d carry %d %d %d\n", u.id,
                    u.player_.getId(), (int)u.typeId, x, y, u.health, (int)u.state->id,
                    (int)u.goldCarry, (int)u.lumberCarry, (int)u.stoneCarry);
    }
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 6) die("usage: drts-peer MAP TICKS K SEED MODE [key=value ...]");
    std::string map = argv[1];
    long ticks = num("TICKS", argv[2]);
    long every_k = num("K", argv[3]);
    std::uint64_t seed = std::strtoull(argv[4], nullptr, 10);
    std::string mode = argv[5];
    if (every_k <= 0) die("K must be positive");
    if (map.empty() || map[0] != '/') die(map + ": give the map as an absolute path");
    {
        // The original's Map reads the tile size from tilesets[0] and throws a bare
        // nlohmann error without it; say which file and what is missing instead.
        std::ifstream in(map);
        if (!in) die(map + ": cannot open");
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(in);
        } catch (const std::exception &e) {
            die(map + ": not JSON: " + e.what());
        }
        if (!j.contains("tilesets") || !j["tilesets"].is_array() || j["tilesets"].empty())
            die(map + ": no tilesets[0]");
        const auto &ts = j["tilesets"][0];
        if (!ts.contains("tilewidth") || !ts.contains("tileheight"))
            die(map + ": tilesets[0] has no tilewidth/tileheight (the original's Map needs them)");
    }

    Config c = Config::defaults();
    c.setGUI("");
    int players = 2;
    for (int i = 6; i < argc; i++) {
        std::string kv = argv[i];
        auto eq = kv.find('=');
        if (eq == std::string::npos) die(kv + ": expected key=value");
        std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
        if (k == "players") players = (int)num(k, v);
        else if (k == "tick_modifier") c.setTickModifier((int)num(k, v));
        else if (k == "instant_town_hall") c.setInstantTownHall(flag(k, v));
        else if (k == "instant_building") c.setInstantBuilding(flag(k, v));
        else if (k == "harvest_forever") c.setHarvestForever(flag(k, v));
        else if (k == "auto_attack") c.setAutoAttack(flag(k, v));
        else if (k == "food_limit") c.setFoodLimit((int)num(k, v));
        else if (k == "farm") c.setFarm(flag(k, v));
        else if (k == "barracks") c.setBarracks(flag(k, v));
        else if (k == "footman") c.setFootman(flag(k, v));
        else if (k == "archer") c.setArcher(flag(k, v));
        else if (k == "start_gold") c.setStartGold((int)num(k, v));
        else if (k == "start_lumber") c.setStartLumber((int)num(k, v));
        else if (k == "start_stone") c.setStartStone((int)num(k, v));
        else if (k == "start_food") c.setStartFood((int)num(k, v));
        else if (k == "terminal_signal") c.setTerminalSignal(flag(k, v));
        else if (k == "tile_damage_modifier") c.setTileDamageModifier(std::atof(v.c_str()));
        else if (k == "yield_modifier") {
            double y = (double)num(k, v);
            c.setYieldModifierGold(y);
            c.setYieldModifierLumber(y);
            c.setYieldModifierStone(y);
        } else die(k + ": unknown key");
    }

    // Actions per tick: script[t] = list of (player, action).
    std::map<long, std::vector<std::pair<int, int>>> script;
    long random_every = 0;
    if (mode.rfind("random:", 0) == 0) {
        random_every = num("random:E", mode.substr(7));
        if (random_every <= 0) die("random:E needs E > 0");
    } else if (mode.rfind("script:", 0) == 0) {
        std::ifstream in(mode.substr(7));
        if (!in) die(mode.substr(7) + ": cannot open the script");
        std::string line;
        int n = 0;
        while (std::getline(in, line)) {
            n++;
            if (line.empty() || line[0] == '#') continue;
            std::istringstream ls(line);
            long t;
            int p, a;
            if (!(ls >> t >> p >> a)) die(mode.substr(7) + ":" + std::to_string(n) + ": expected TICK PLAYER ACTION");
            script[t].push_back({p, a});
        }
    } else {
        die(mode + ": MODE is random:E or script:FILE");
    }

    Game game(map, c);
    for (int i = 0; i < players; i++) game.addPlayer();
    if ((int)game.players.size() != players) die("the map has fewer spawn tiles than players");
    game.setMaxFPS(0);
    game.start();
    drts_peer_seed_rolls(seed);
    Stream actions{seed ^ ACTION_SALT};

    // A script is named by its kind only, so that traces do not carry a machine's paths.
    std::printf("# drts-peer seed %llu mode %s\n", (unsigned long long)seed,
                random_every > 0 ? mode.c_str() : "script");
    print_state(game);
    for (long t = 0; t < ticks && !game.terminal; t++) {
        if (random_every > 0) {
            for (int p = 0; p < players; p++) {
                int a = 16;
                if (t % random_every == 0) a = 1 + (int)(actions.next() % 16);
                if (std::getenv("DRTS_PEER_ACTIONS")) std::printf("act %ld %d %d\n", t, p, a);
                game.players[p].do_action(a);
            }
        } else {
            auto it = script.find(t);
            if (it != script.end()) {
                for (auto &pa : it->second) {
                    if (pa.first < 0 || pa.first >= players) die("script: no player " + std::to_string(pa.first));
                    game.players[pa.first].do_action(pa.second);
                }
            }
        }
        game.update();
        if ((long)game.getTicks() % every_k == 0 || game.terminal) print_state(game);
        std::fflush(stdout);
    }
    std::printf("end tick %llu terminal %d\n", (unsigned long long)game.getTicks(), game.terminal ? 1 : 0);
    return 0;
}
