#!/usr/bin/env bash
# Sets up the original Deep Warehouse as a peer, from nothing but a local snapshot of its source.
#
#   bridges/warehouse/peer/setup.sh SNAPSHOT [DEST]
#   WAREHOUSE_SRC=SNAPSHOT bridges/warehouse/peer/setup.sh
#
# SNAPSHOT is a copy of github.com/cair/deep-warehouse: either a bare or normal git directory
# (its commit 93cb7329c28733083b48ab6afd3de91676852175 is taken with `git archive`), or an already
# extracted tree (a `git archive` or a checkout) with deep_logistics/ at its top. This script cannot
# download it; get the snapshot first (e.g. `git clone --bare https://github.com/cair/deep-warehouse`).
#
# DEST defaults to /tmp/whpeer. It gets:
#   DEST/orig   deep_logistics/ and experiments/ (with experiment_3), unmodified
#   DEST/venv   Python 3.11 with numpy 1.23.5 from PyPI (numpy >= 1.24 lacks np.object, BUG-23)
# The pygame stand-in is not installed: orig.py writes it into a temporary directory at import.
set -euo pipefail
commit=93cb7329c28733083b48ab6afd3de91676852175
src=${1:-${WAREHOUSE_SRC:-}}
dest=${2:-/tmp/whpeer}
if [ -z "$src" ]; then
    echo "setup.sh: give the deep-warehouse snapshot as the first argument or WAREHOUSE_SRC" >&2
    echo "  (a git dir holding commit $commit, or an extracted tree with deep_logistics/)" >&2
    exit 2
fi
if [ ! -e "$src" ]; then
    echo "setup.sh: snapshot $src does not exist" >&2
    exit 2
fi

mkdir -p "$dest"
rm -rf "$dest/orig"
mkdir -p "$dest/orig"
paths=(deep_logistics experiments/__init__.py experiments/experiment_3)
if git --git-dir="$src" rev-parse --verify -q "$commit^{commit}" >/dev/null 2>&1; then
    git --git-dir="$src" archive "$commit" "${paths[@]}" | tar -x -C "$dest/orig"
    echo "setup.sh: extracted ${paths[*]} of $commit from $src"
elif [ -d "$src/.git" ] && git -C "$src" rev-parse --verify -q "$commit^{commit}" >/dev/null 2>&1; then
    git -C "$src" archive "$commit" "${paths[@]}" | tar -x -C "$dest/orig"
    echo "setup.sh: extracted ${paths[*]} of $commit from $src"
elif [ -f "$src/deep_logistics/environment.py" ]; then
    for p in "${paths[@]}"; do
        mkdir -p "$dest/orig/$(dirname "$p")"
        cp -r "$src/$p" "$dest/orig/$p"
    done
    echo "setup.sh: copied ${paths[*]} from the tree $src (its commit is not checked)"
else
    echo "setup.sh: $src is neither a git dir holding $commit nor a tree with deep_logistics/" >&2
    exit 2
fi
for f in deep_logistics/environment.py experiments/experiment_3/state_representations.py \
         experiments/experiment_3/reward_functions.py; do
    [ -f "$dest/orig/$f" ] || { echo "setup.sh: the snapshot lacks $f" >&2; exit 2; }
done

py=""
for c in "$HOME"/.pyenv/versions/3.11.*/bin/python3 "$(command -v python3.11 || true)"; do
    if [ -n "$c" ] && [ -x "$c" ]; then py=$c; break; fi
done
if [ -z "$py" ]; then
    echo "setup.sh: no Python 3.11 found (looked in ~/.pyenv/versions/3.11.* and PATH)" >&2
    exit 2
fi
if [ ! -x "$dest/venv/bin/python" ]; then
    "$py" -m venv "$dest/venv"
fi
"$dest/venv/bin/pip" install -q numpy==1.23.5
here=$(cd "$(dirname "$0")" && pwd)
"$dest/venv/bin/python" -c "
import sys; sys.path.insert(0, '$here')
import orig
o = orig.load('$dest/orig')
env = orig.build(o, 11, 11)
orig.add_coagents(o, env, 10)
print('setup.sh: the original imports and builds 11x11 with 10 taxis; delivery points',
      [(int(c.x), int(c.y)) for c in env.delivery_points.data])
"
echo "setup.sh: done; run e.g. $dest/venv/bin/python $here/record.py --orig $dest/orig --out /tmp/t.jsonl"
