#!/usr/bin/env bash
# Builds `drts-peer`, a headless runner over the original Deep RTS C++ core, so that bot-host's
# engine can be compared with it in lockstep (README.md in this folder).
#
#   bridges/deeprts/peer/build.sh DEEPRTS_SRC [OUT] [--asan]   (OUT: /tmp/drts/peer)
#
# DEEPRTS_SRC is a checkout of cair/deep-rts (src/, include/DeepRTS/ and
# DeepRTS/python/assets/tile_properties.json in it). Nothing here fetches it. The checkout is
# copied, never changed; only the core (game, map, tiles, units, states, pathfinder) is
# compiled, with the stubs in stubs/ for the libraries that only its GUI, logging, Python
# tensor and random seeding need. Needs g++ (C++17) and nlohmann-json (Debian:
# nlohmann-json3-dev). --asan builds with -O1 -g and AddressSanitizer, to say where a crash is.
set -euo pipefail
src=${1:?usage: build.sh DEEPRTS_SRC [OUT] [--asan]}
out=${2:-/tmp/drts/peer}
asan=false
[ "${3:-}" = --asan ] && asan=true
here=$(cd "$(dirname "$0")" && pwd)

for need in src/Game.cpp src/Unit.cpp include/DeepRTS/Game.h DeepRTS/python/assets/tile_properties.json; do
    if [ ! -e "$src/$need" ]; then
        echo "build.sh: $src has no $need: give the root of a cair/deep-rts checkout" >&2
        exit 2
    fi
done
if ! echo '#include <nlohmann/json.hpp>' | g++ -std=c++17 -x c++ -fsyntax-only - 2>/dev/null; then
    echo "build.sh: nlohmann/json.hpp not found (Debian: apt-get install nlohmann-json3-dev)" >&2
    exit 2
fi

mkdir -p "$out/obj" "$out/assets"
rm -rf "$out/src"
mkdir -p "$out/src"
cp -r "$src/src" "$src/include" "$out/src/"
cp "$src/DeepRTS/python/assets/tile_properties.json" "$out/assets/"
cp "$here/runner.cc" "$out/src/runner.cc"

# No -ffast-math (the original's release flags have it): the damage formula must round as
# IEEE doubles do, as bot-host's does.
# -include climits: Unit.cpp uses INT_MAX without including it (its own build got it through
# another header).
flags="-std=c++17 -O2 -w -include climits"
ldflags=""
if $asan; then
    flags="-std=c++17 -O1 -g -w -include climits -fsanitize=address,undefined -fno-omit-frame-pointer"
    ldflags="-fsanitize=address,undefined"
fi
inc="-I$here/stubs -I$out/src/include/DeepRTS -I$out/src/include"
sources="src/Game.cpp src/Map.cpp src/Player.cpp src/ResourceLoader.cpp src/Tile.cpp
    src/Tilemap.cpp src/Unit.cpp src/UnitManager.cpp src/util/Pathfinder.cpp
    src/state/BaseState.cpp src/state/Building.cpp src/state/Combat.cpp src/state/Dead.cpp
    src/state/Despawned.cpp src/state/Harvesting.cpp src/state/Idle.cpp src/state/Spawning.cpp
    src/state/StateManager.cpp src/state/Walking.cpp runner.cc"
objs=""
for s in $sources; do
    o="$out/obj/$(echo "$s" | tr / _).o"
    objs="$objs $o"
    # shellcheck disable=SC2086
    g++ $flags $inc -c "$out/src/$s" -o "$o" || { echo "build.sh: compiling $s failed (above)" >&2; exit 1; }
done
# shellcheck disable=SC2086
g++ $ldflags -o "$out/drts-peer" $objs
cat > "$out/drts-peer.sh" <<SH
#!/usr/bin/env bash
DRTS_PEER_ASSETS="$out/assets" exec "$out/drts-peer" "\$@"
SH
chmod +x "$out/drts-peer.sh"
echo "built $out/drts-peer (run it through $out/drts-peer.sh, which points it at its assets)"
