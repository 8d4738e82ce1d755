#!/usr/bin/env bash
# The pairings of bridges/elf/tests/winrates.rs, played on ELF's own engine.
#
#   bridges/elf/peer/measure.sh [ELF_PEER] [GAMES]
#
# ELF_PEER defaults to target/elf-peer/elf-peer (made by build.sh), GAMES to 2500.
set -euo pipefail
bin=${1:-target/elf-peer/elf-peer}
games=${2:-2500}
if [ ! -x "$bin" ]; then
    echo "measure.sh: no runner at $bin: build it with bridges/elf/peer/build.sh ELF_SRC" >&2
    exit 2
fi
"$bin" hitandrun 1 simple 1 "$games" 1
"$bin" simple 20 random 50 "$games" 1
"$bin" hitandrun 20 random 50 "$games" 1
