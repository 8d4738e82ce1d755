#!/usr/bin/env bash
# Fuzz every parser of outside input with libFuzzer (cargo-fuzz), over the committed seeds.
#
#   tests/fuzz/run.sh smoke [SECONDS]   each target for SECONDS (default 5): CI's smoke
#   tests/fuzz/run.sh long  [RUNS]      each target for RUNS executions (default 1000000)
#   tests/fuzz/run.sh one TARGET [libFuzzer flags...]
#
# Stable Rust builds the targets without a sanitizer (`-s none`: coverage-guided, with Rust's
# own overflow and bounds checks). Where a nightly toolchain is installed, `long` and `one`
# use it with AddressSanitizer (unless FUZZ_SANITIZER=none): it instruments the Rust code,
# our `unsafe` included; the C inside (Lua, libtorch) is not instrumented, but its mallocs
# and frees go through ASan's allocator. New inputs the
# fuzzer keeps go to a scratch folder, never into the committed corpus; a crashing input is
# written to tests/fuzz/libfuzzer/artifacts/TARGET/ (copy it to tests/fuzz/regressions/TARGET/
# with the fix). Needs cargo-fuzz (`cargo install cargo-fuzz --locked`) and LIBTORCH set as
# for the main build (`source .ci/libtorch.sh`).
set -euo pipefail
cd "$(dirname "$0")/../.."
fuzz_dir=tests/fuzz/libfuzzer
mode=${1:-smoke}
targets=(microrts_map microrts_protocol deeprts_map elf_map sc2_response checkpoint lua_scenario warehouse_map warehouse_trace)

# No toolchain named for the plain build: the one rust-toolchain.toml gives the main build.
toolchain=()
sanitizer=none
if [ "$mode" != smoke ] && [ "${FUZZ_SANITIZER:-address}" = address ] &&
    cargo +nightly --version >/dev/null 2>&1; then
    toolchain=(+nightly)
    sanitizer=address
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/bot-host-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT

# The smoke builds without optimisation (a third of the build time; it runs seconds, not
# millions of inputs); the long runs build optimised.
profile=()
[ "$mode" = smoke ] && profile=(--dev)
# FUZZ_TARGET_DIR: build somewhere else (e.g. an ASan build beside a running plain one).
[ -n "${FUZZ_TARGET_DIR:-}" ] && profile+=(--target-dir "$FUZZ_TARGET_DIR")

build() {
    cargo "${toolchain[@]}" fuzz build --fuzz-dir "$fuzz_dir" -s "$sanitizer" "${profile[@]}" "$@"
}

# run TARGET FLAGS...: one libFuzzer run over a scratch corpus and the committed seeds.
run() {
    local t=$1
    shift
    mkdir -p "$work/$t" "$fuzz_dir/artifacts/$t"
    cargo "${toolchain[@]}" fuzz run --fuzz-dir "$fuzz_dir" -s "$sanitizer" "${profile[@]}" "$t" \
        "$work/$t" "tests/fuzz/corpus/$t" -- \
        -max_len=65536 -timeout=10 -rss_limit_mb=4096 \
        -artifact_prefix="$fuzz_dir/artifacts/$t/" -print_final_stats=1 "$@"
}

case "$mode" in
smoke)
    secs=${2:-5}
    build
    for t in "${targets[@]}"; do
        echo "== fuzz smoke: $t (${secs}s)"
        if ! run "$t" -max_total_time="$secs" >"$work/$t.log" 2>&1; then
            tail -n 40 "$work/$t.log"
            echo "fuzz target $t failed: the input is in $fuzz_dir/artifacts/$t/"
            exit 1
        fi
        grep -E '^Done [0-9]+ runs' "$work/$t.log" || tail -n 3 "$work/$t.log"
    done
    ;;
long)
    runs=${2:-1000000}
    build
    printf '| target | executions | crashes | seconds | toolchain, sanitizer |\n|---|---|---|---|---|\n' >"$work/table"
    for t in "${targets[@]}"; do
        echo "== fuzz long: $t ($runs runs, ${toolchain[*]:-default toolchain}, -s $sanitizer)"
        start=$(date +%s)
        status=0
        run "$t" -runs="$runs" >"$work/$t.log" 2>&1 || status=$?
        secs=$(($(date +%s) - start))
        execs=$(grep -oE 'stat::number_of_executed_units: [0-9]+' "$work/$t.log" | grep -oE '[0-9]+$' || echo '?')
        crashes=$(find "$fuzz_dir/artifacts/$t" -type f -newermt "@$start" | wc -l)
        tail -n 3 "$work/$t.log"
        [ "$status" -eq 0 ] || echo "fuzz target $t exited with $status (see its artifacts)"
        echo "| $t | $execs | $crashes | $secs | ${toolchain[*]:-+stable}, $sanitizer |" >>"$work/table"
    done
    cat "$work/table"
    ;;
one)
    t=${2:?usage: run.sh one TARGET [libFuzzer flags...]}
    shift 2
    build "$t"
    run "$t" "$@"
    ;;
*)
    echo "usage: $0 smoke [SECONDS] | long [RUNS] | one TARGET [flags...]" >&2
    exit 2
    ;;
esac
