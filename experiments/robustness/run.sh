#!/usr/bin/env bash
# The shipped policy beside `switch` on the robustness grid, on the block of its committed grid (results/robustness_6700000).
set -euo pipefail
pps-robust configs/robustness_insert.yaml --policies pretrained switch --seed 6700000 --out out/robust_6700000 --workers 2 "$@"
