#!/usr/bin/env bash
# The main job: install gaitdyn (with the plot extra) into .venv, simulate the embedded
# default scenario, print its event table and write the figure to step.png.
# Extra arguments go to `python -m gaitdyn walk` (e.g. --perturb left_ankle:phase1:+20%).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv
  .venv/bin/python -m pip install --quiet --upgrade pip
fi
.venv/bin/python -m pip install --quiet './crates/gait-py[plot]'
.venv/bin/python -m gaitdyn walk --plot step.png "$@"
