#!/usr/bin/env bash
# PPO from scratch over training seeds 3-10 at 1 M env steps, and seeds 3-8 at 409 600 (see README.md).
# The trials' records are kept in results/ (committed): on another machine the same command trains only the
# trials that are not finished there, an unfinished one from the checkpoint it kept.
set -euo pipefail
here=$(dirname "$0")
pps-sweep "$here/sweep_1m.yaml" --out out/scratch_1m --records "$here/results/sweep_1m" "$@"
pps-sweep "$here/budget_409600.yaml" --out out/scratch_budget_409600 --records "$here/results/budget_409600" "$@"
