#!/usr/bin/env bash
# Every test: the Rust workspace (release build: the energy and convergence tests integrate
# hundreds of thousands of steps) and the Python package in a fresh virtualenv, including the
# headless-Chromium test of the explorer. Installs what it needs: Python packages from PyPI
# (maturin, numpy, pytest, matplotlib, pandas, selenium) and, when run as root on Debian,
# `chromium` and `chromium-driver` with apt-get.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== Rust: cargo test (workspace, release) =="
cargo test --release --workspace --exclude gait-py

if ! command -v chromium >/dev/null 2>&1 || ! command -v chromedriver >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "== apt-get install chromium chromium-driver (browser test) =="
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null
  else
    echo "(no root/apt-get: the browser test will be skipped)"
  fi
fi

echo "== Python: build and install gaitdyn into .venv-test =="
python3 -m venv .venv-test
.venv-test/bin/python -m pip install --quiet --upgrade pip
.venv-test/bin/python -m pip install --quiet './crates/gait-py[test,plot,pandas]' selenium

echo "== Python: pytest =="
GAITDYN_NO_DOCS_SCREENSHOT=1 .venv-test/bin/python -m pytest crates/gait-py/tests -q
