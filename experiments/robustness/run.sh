#!/usr/bin/env bash
# The shipped policy beside `switch` on the robustness grid, on the block of the committed grid (results/robustness_5600000).
set -euo pipefail
pps-robust configs/robustness_insert.yaml --policies pretrained switch --seed 5600000 --out out/robust_5600000 --workers 2 "$@"
