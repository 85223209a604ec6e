#!/usr/bin/env bash
# The from-scratch config over training seeds 0-2 at 1 M env steps (see README.md; about 2 h here).
set -euo pipefail
pps-sweep "$(dirname "$0")/sweeps/scratch_start_shape.yaml" --out out/sweep_scratch_start_shape "$@"
