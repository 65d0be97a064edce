#!/usr/bin/env bash
# gaitdyn side by side with MuJoCo and Pinocchio (benchmark only; the peers are never needed
# by the library or its tests). Creates benches/peers/.venv, installs the peers and
# ./crates/gait-py (built by maturin through pip), runs compare.py, writes results.md.
#   bash benches/peers/run.sh [--skip-cargo] [--quick]
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
PY="${PYTHON:-python3}"
VENV="$HERE/.venv"
if [ ! -x "$VENV/bin/python" ]; then
    "$PY" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install -q --upgrade pip
"$VENV/bin/python" -m pip install -q -r "$HERE/requirements.txt"
"$VENV/bin/python" -m pip install -q --force-reinstall --no-deps "$ROOT/crates/gait-py"
cd "$ROOT"
exec "$VENV/bin/python" "$HERE/compare.py" --out "$HERE/results.md" "$@"
