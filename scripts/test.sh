#!/usr/bin/env bash
# Every test: the Rust workspace (release build: the energy and convergence tests integrate
# hundreds of thousands of steps) and the Python package in a fresh virtualenv.
# Installs what it needs (PyPI: maturin, numpy, pytest).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Rust: cargo test (workspace, release) =="
cargo test --release --workspace --exclude gait-py

echo "== Python: build and install gaitdyn into .venv-test =="
python3 -m venv .venv-test
.venv-test/bin/python -m pip install --quiet --upgrade pip
.venv-test/bin/python -m pip install --quiet './crates/gait-py[test]'

echo "== Python: pytest =="
.venv-test/bin/python -m pytest crates/gait-py/tests -q
