#!/usr/bin/env bash
# The three tasks' scripted policies and the shipped policy on the same episodes under the mechanism model
# before the cheaper model (commit d6a68bd: driver bodies, dampers in the PD plugin) and under today's
# (see README.md). The earlier model runs from a git worktree of that commit put first on PYTHONPATH; the
# policies and the evaluation are today's pps_agents. About 25 min on 2 cores.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
before=d6a68bd
tree="$root/out/cheaper_model/before_tree"
if [ ! -d "$tree" ]; then
    git -C "$root" worktree add --detach "$tree" "$before"
fi
evaluate() {  # model (before|after), the pps_gym source to use
    local out="$here/results/$1"
    local eval=(env PYTHONPATH="$2" pps-eval --episodes 200 --no-progress)
    "${eval[@]}" stiff compliant switch early_switch --env-id PPS-Insert-v0 --seed 6300000 --out "$out/insert"
    "${eval[@]}" stiff compliant --env-id PPS-Track-v0 --seed 6300000 --out "$out/track"
    "${eval[@]}" stiff compliant switch stiff_active --env-id PPS-Flush-v0 --seed 6300000 --out "$out/flush"
    "${eval[@]}" pretrained --env-id PPS-Insert-v0 --seed 6400000 --out "$out/pretrained"
}
evaluate before "$tree"
evaluate after "$root"
git -C "$root" worktree remove --force "$tree"
