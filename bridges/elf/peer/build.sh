#!/usr/bin/env bash
# Builds `elf-peer`, a headless match runner over ELF's own C++ Mini-RTS engine, so that the
# win rates of this bridge can be set beside the original's (README.md in this folder).
#
#   bridges/elf/peer/build.sh [--hide-resources] ELF_SRC [OUT]   (OUT: target/elf-peer)
#
# --hide-resources: give resource fields no sight, as later ELF versions do (`// Hide
# resources` in Player::ComputeFOW) and bot-host does, for a checkout whose ComputeFOW still
# lets a resource field see its own cell.
#
# ELF_SRC is a checkout of ELF's source with rts/engine, rts/game_MC and elf/ in it. ELF is on
# no package registry, so nothing here fetches it and CI does not run this. The checkout is
# copied, never changed.
set -euo pipefail

hide_resources=false
if [ "${1:-}" = --hide-resources ]; then
    hide_resources=true
    shift
fi
src=${1:?usage: build.sh [--hide-resources] ELF_SRC [OUT]}
out=${2:-target/elf-peer}
here=$(cd "$(dirname "$0")" && pwd)

for dir in rts/engine rts/game_MC elf; do
    if [ ! -d "$src/$dir" ]; then
        echo "build.sh: $src has no $dir/: give the root of an ELF checkout" >&2
        exit 2
    fi
done

mkdir -p "$out/src/rts" "$out/obj"
rm -rf "$out/src/rts/engine" "$out/src/rts/game_MC" "$out/src/elf"
cp -r "$src/rts/engine" "$src/rts/game_MC" "$out/src/rts/"
cp -r "$src/elf" "$out/src/"

# ELF generates its command classes from the .def files at build time.
(cd "$out/src/rts/engine" &&
    python3 compile_cmds.py --def_file cmd --name engine &&
    python3 compile_cmds.py --def_file cmd_specific --name engine_specific)
(cd "$out/src/rts/game_MC" &&
    python3 ../engine/compile_cmds.py --def_file cmd_specific --name minirts_specific)

# game_MC/gamedef.cc also registers ELF's AI classes, which pull in its Python bindings. The
# runner drives the rule actor itself, so that registration is cut from the copy; the game
# definition (unit table, start commands, winner rule) stays as it is.
python3 - "$out/src/rts/game_MC/gamedef.cc" <<'PY'
import re, sys
path = sys.argv[1]
text = open(path, newline="").read()
cut = re.sub(r'#include "(engine/ai\.h|rule_ai\.h)"\r?\n', "", text)
cut, n = re.subn(r"\r?\n[ \t]*// InitAI\..*?(?=\r?\n\}\r?\n)", "", cut, flags=re.S)
if n != 1:
    sys.exit(f"build.sh: {path}: no `// InitAI.` block in GameDef::GlobalInit to cut")
open(path, "w", newline="").write(cut)
PY

if $hide_resources; then
    python3 - "$out/src/rts/engine/player.cc" <<'PY'
import re, sys
path = sys.argv[1]
text = open(path, newline="").read()
if "// Hide resources" in text:
    sys.exit(0)
pattern = r"(void Player::ComputeFOW\(const Units &units\) \{.*?const Unit \*u = it->second\.get\(\);\r?\n)"
cut, n = re.subn(pattern, r"\1        if (u->GetUnitType() == RESOURCE) continue;  // Hide resources\n", text, count=1, flags=re.S)
if n != 1:
    sys.exit(f"build.sh: {path}: no ComputeFOW unit loop to patch")
open(path, "w", newline="").write(cut)
PY
fi

sources="rts/engine/bullet.cc rts/engine/cmd.cc rts/engine/cmd_receiver.cc
    rts/engine/cmd_specific.cc rts/engine/cmd_util.cc rts/engine/game_env.cc
    rts/engine/game_state.cc rts/engine/gamedef.cc rts/engine/map.cc rts/engine/player.cc
    rts/engine/rule_actor.cc rts/engine/unit.cc rts/game_MC/cmd_specific.cc
    rts/game_MC/gamedef.cc rts/game_MC/mc_rule_actor.cc"
cp "$here/runner.cc" "$out/src/runner.cc"
objs=""
pids=""
for s in $sources runner.cc; do
    o="$out/obj/$(echo "$s" | tr / _).o"
    objs="$objs $o"
    g++ -std=c++14 -O3 -w -I"$out/src" -I"$out/src/rts" -I"$out/src/rts/engine" -c "$out/src/$s" -o "$o" &
    pids="$pids $!"
done
for pid in $pids; do
    wait "$pid" || { echo "build.sh: a compile failed (above)" >&2; exit 1; }
done
# shellcheck disable=SC2086
g++ -O3 -o "$out/elf-peer" $objs -lpthread
echo "built $out/elf-peer"
