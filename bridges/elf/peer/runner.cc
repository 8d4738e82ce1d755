// elf-peer: plays Mini-RTS games on ELF's own C++ engine, headless, and tallies them.
//
// Written for bot-host (not part of ELF). It links ELF's engine (rts/engine), the Mini-RTS
// game definition and its rule actor (rts/game_MC) and drives them the way ELF's game loop
// (`elf::GameBaseT::Step`) does: every tick, each player whose interval divides the tick
// decides and its commands are sent, then `RTSState::PostAct` runs the tick (bullets,
// durative commands, immediate commands, fog, winner, stall check).
//
// The players decide as ELF's do, through `MCRuleActor`:
// - simple, hitandrun: `GetActSimpleState` / `GetActHitAndRunState`, then `ActByState`
//   (what `RTSMCAction::Send` does for AI_SIMPLE and AI_HIT_AND_RUN);
// - random: one of the nine global actions, uniformly, then `ActByState` (what an untrained
//   AI_NN's STATE9 action does).
//
// usage: elf-peer BOT_A EVERY_A BOT_B EVERY_B GAMES FIRST_SEED [MAX_TICK]
// Game g uses ELF's seed FIRST_SEED + g; BOT_A sits in seat g % 2. Environment:
// - ELF_PEER_GAMES=1 prints one line per game;
// - ELF_PEER_MAP=PATH writes the first game's start (tick 3, when ELF's generator is done)
//   as a bot-host map file, units in id order, so that bot-host can play the same start;
// - ELF_PEER_TRACE=K prints the first game's state every K ticks from tick 3 (resources,
//   then every unit: raw id, owner, type, position, hp; then the end tick and the winner,
//   -1 for none), the format of bot-host's
//   `cargo run -p elf --example lockstep`, so the two traces can be diffed;
// - ELF_PEER_ACTIONS=PATH writes the first game's random choices, one `tick seat action`
//   line each, for that example to replay.
#include "engine/game_state.h"
#include "engine/cmd.gen.h"
#include "engine/cmd_specific.gen.h"
#include "game_MC/cmd_specific.gen.h"
#include "game_MC/mc_rule_actor.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

enum Kind { SIMPLE, HITANDRUN, RANDOM };

// Type names as bot-host's map files spell them, in ELF's UnitType order.
static const char *const TYPE_NAMES[] = {"resource", "worker", "melee", "range", "barracks", "base"};

static const char *type_name(UnitType t) {
    const int i = static_cast<int>(t);
    return i >= 0 && i < 6 ? TYPE_NAMES[i] : "unknown";
}

static void write_map(const GameEnv &env, const char *path) {
    FILE *f = fopen(path, "w");
    if (f == nullptr) {
        fprintf(stderr, "elf-peer: cannot write the map file %s\n", path);
        exit(1);
    }
    fprintf(f, "# ELF's generated start at tick 3, written by elf-peer\nsize 20 20\n");
    for (int p = 0; p < env.GetNumOfPlayers(); ++p) fprintf(f, "resource %d %d\n", p, env.GetPlayer(p).GetResource());
    // In creation order (the raw id), so that bot-host numbers the units as ELF did.
    std::vector<const Unit *> units;
    for (const auto &kv : env.GetUnits()) units.push_back(kv.second.get());
    std::sort(units.begin(), units.end(), [](const Unit *a, const Unit *b) {
        return (a->GetId() & 0xffffff) < (b->GetId() & 0xffffff);
    });
    for (const Unit *u : units) {
        fprintf(f, "unit %d %s %g %g\n", u->GetPlayerId(), type_name(u->GetUnitType()), u->GetPointF().x, u->GetPointF().y);
    }
    fclose(f);
}

static void print_state(const GameEnv &env, Tick t) {
    printf("tick %d res %d %d\n", t, env.GetPlayer(0).GetResource(), env.GetPlayer(1).GetResource());
    for (const auto &kv : env.GetUnits()) {
        const Unit &u = *kv.second;
        printf("  %d p%d %s %.3f %.3f hp %d\n", u.GetId() & 0xffffff, u.GetPlayerId(), type_name(u.GetUnitType()),
               u.GetPointF().x, u.GetPointF().y, u.GetProperty()._hp);
    }
}

// One decision of one player, applied as ELF's RTSMCAction applies it.
struct Decision : public RTSAction {
    Kind kind = SIMPLE;
    int action = 0;  // for RANDOM

    bool Send(const GameEnv &env, CmdReceiver &receiver) override {
        MCRuleActor actor;
        actor.SetPlayerId(_player_id);
        actor.SetReceiver(&receiver);
        std::vector<int> state(NUM_AISTATE, 0);
        std::string comment;
        if (actor.GatherInfo(env, &comment, &_cmds)) {
            switch (kind) {
                case SIMPLE: actor.GetActSimpleState(&state); break;
                case HITANDRUN: actor.GetActHitAndRunState(&state); break;
                case RANDOM: state[action] = 1; break;
            }
            actor.ActByState(env, state, &comment, &_cmds);
        }
        return RTSAction::Send(env, receiver);
    }
};

static Kind parse_kind(const char *s) {
    const std::string name(s);
    if (name == "simple") return SIMPLE;
    if (name == "hitandrun") return HITANDRUN;
    if (name == "random") return RANDOM;
    fprintf(stderr, "elf-peer: unknown player `%s` (simple, hitandrun, random)\n", s);
    exit(2);
}

static int parse_positive(const char *what, const char *s) {
    char *end = nullptr;
    long v = strtol(s, &end, 10);
    if (*s == '\0' || *end != '\0' || v < 1 || v > 1000000000) {
        fprintf(stderr, "elf-peer: %s must be a whole number >= 1, got `%s`\n", what, s);
        exit(2);
    }
    return static_cast<int>(v);
}

int main(int argc, char **argv) {
    if (argc < 7 || argc > 8) {
        fprintf(stderr, "usage: %s BOT_A EVERY_A BOT_B EVERY_B GAMES FIRST_SEED [MAX_TICK]\n", argv[0]);
        return 2;
    }
    const Kind kinds[2] = {parse_kind(argv[1]), parse_kind(argv[3])};
    const int every[2] = {parse_positive("EVERY_A", argv[2]), parse_positive("EVERY_B", argv[4])};
    const int games = parse_positive("GAMES", argv[5]);
    // ELF takes seed 0 to mean "from the clock", so seeds start at 1.
    const int first_seed = parse_positive("FIRST_SEED", argv[6]);
    const int max_tick = argc > 7 ? parse_positive("MAX_TICK", argv[7]) : 30000;
    const bool per_game = getenv("ELF_PEER_GAMES") != nullptr;
    const char *map_path = getenv("ELF_PEER_MAP");
    const int trace_every = getenv("ELF_PEER_TRACE") ? parse_positive("ELF_PEER_TRACE", getenv("ELF_PEER_TRACE")) : 0;
    FILE *actions_out = nullptr;
    if (const char *path = getenv("ELF_PEER_ACTIONS")) {
        actions_out = fopen(path, "w");
        if (actions_out == nullptr) {
            fprintf(stderr, "elf-peer: cannot write the actions file %s\n", path);
            return 1;
        }
    }

    GameDef::GlobalInit();
    int wins = 0, losses = 0, timeouts = 0, stalls = 0;
    long long ticks = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int g = 0; g < games; ++g) {
        const int seat_a = g % 2;
        Kind seat_kind[2];
        int seat_every[2];
        seat_kind[seat_a] = kinds[0];
        seat_every[seat_a] = every[0];
        seat_kind[1 - seat_a] = kinds[1];
        seat_every[1 - seat_a] = every[1];
        std::mt19937 rng(static_cast<unsigned>(first_seed + g) * 2654435761u);
        std::uniform_int_distribution<int> uniform(0, NUM_AISTATE - 1);

        RTSGameOptions options;
        options.seed = first_seed + g;
        options.max_tick = max_tick;
        RTSState state;
        state.AppendPlayer("player 0");
        state.AppendPlayer("player 1");
        state.Prepare(options, nullptr);
        elf::GameResult result = elf::GAME_NORMAL;
        while (result == elf::GAME_NORMAL) {
            state.PreAct();
            const Tick t = state.GetTick();
            for (int p = 0; p < 2; ++p) {
                if (t % seat_every[p] != 0) continue;
                Decision d;
                d.Init(p, "elf-peer");
                d.kind = seat_kind[p];
                if (d.kind == RANDOM) {
                    d.action = uniform(rng);
                    if (g == 0 && actions_out != nullptr) fprintf(actions_out, "%d %d %d\n", t, p, d.action);
                }
                state.forward(d);
            }
            // The state a tick's decisions see: after the previous tick ran.
            if (g == 0 && t >= 3) {
                if (t == 3 && map_path != nullptr) write_map(state.env(), map_path);
                if (trace_every > 0 && (t - 3) % trace_every == 0) print_state(state.env(), t);
            }
            result = state.PostAct();
            state.IncTick();
        }
        const PlayerId winner = state.env().GetWinnerId();
        if (g == 0 && trace_every > 0) printf("end tick %d winner %d\n", state.GetTick(), winner);
        ticks += state.GetTick();
        const char *outcome;
        if (result == elf::GAME_ERROR) { stalls++; outcome = "stalled"; }
        else if (winner == seat_a) { wins++; outcome = "won"; }
        else if (winner == 1 - seat_a) { losses++; outcome = "lost"; }
        else { timeouts++; outcome = "timeout"; }
        if (per_game) printf("game %d seed %d seat %d: %s at tick %d\n", g, options.seed, seat_a, outcome, state.GetTick());
    }
    if (actions_out != nullptr) fclose(actions_out);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    printf("%s every %d vs %s every %d, %d games from seed %d: %d won, %d lost, %d timeouts, %d stalled -> %.1f%% won; %lld ticks, %.0f ticks/s\n",
           argv[1], every[0], argv[3], every[1], games, first_seed, wins, losses, timeouts, stalls,
           100.0 * wins / games, ticks, ticks / secs);
    return 0;
}
