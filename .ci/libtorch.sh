# shellcheck shell=bash
# Sourced by .ci/test and .ci/demo: make sure libtorch 2.13.0 (what tch 0.26 needs) is there
# and export LIBTORCH for torch-sys.
#
# - LIBTORCH already set: used as is (an official libtorch zip, or any torch/ folder).
# - Otherwise PyPI torch==2.13.0 is installed once into a virtual environment under
#   $BOT_HOST_CACHE (default ~/.cache/bot-host/torch-2.13.0, about 4.7 GB with its CUDA
#   libraries) and LIBTORCH points at its site-packages/torch.

TORCH_VERSION=2.13.0
BOT_HOST_CACHE=${BOT_HOST_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/bot-host}

libtorch_from_venv() {
    local venv=$BOT_HOST_CACHE/torch-$TORCH_VERSION
    local torch
    torch=$(compgen -G "$venv/lib/python3*/site-packages/torch" | head -n 1 || true)
    if [ -z "$torch" ] || [ ! -e "$torch/lib/libtorch_cpu.so" ] || [ ! -f "$venv/.complete" ]; then
        echo "setup: installing PyPI torch==$TORCH_VERSION into $venv (once; ~4.7 GB)" >&2
        rm -rf "$venv"
        mkdir -p "$BOT_HOST_CACHE"
        python3 -m venv "$venv"
        "$venv/bin/pip" install --quiet --disable-pip-version-check "torch==$TORCH_VERSION"
        touch "$venv/.complete"
        torch=$(compgen -G "$venv/lib/python3*/site-packages/torch" | head -n 1)
    fi
    printf '%s\n' "$torch"
}

if [ -z "${LIBTORCH:-}" ]; then
    LIBTORCH=$(libtorch_from_venv)
fi
if [ ! -d "$LIBTORCH/lib" ]; then
    echo "setup: LIBTORCH=$LIBTORCH has no lib/ folder; unset LIBTORCH to install torch==$TORCH_VERSION" >&2
    return 1 2>/dev/null || exit 1
fi
export LIBTORCH
echo "setup: LIBTORCH=$LIBTORCH" >&2
