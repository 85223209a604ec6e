#!/usr/bin/env bash
# Every scripted policy of the three tasks on the same fresh 200 episodes in both engines (blocks 7700000,
# 7800000, 7900000) and the shipped policy beside stiff (block 7600000, the benchmark's targets checked), then
# the comparison (compare.py -> results/agreement.md). See README.md. About 8 min on 2 cores; a task already
# evaluated in an engine is kept (delete its folder to run it again).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
evaluate() {  # engine, env id, first seed, folder, policies...
    local engine=$1 env_id=$2 seed=$3 folder=$4
    shift 4
    local out="$here/results/$engine/$folder"
    [ -f "$out/episodes.csv" ] && return
    pps-eval "$@" --env-id "$env_id" --seed "$seed" --episodes 200 --no-progress --env-set "engine=$engine" --out "$out"
}
for engine in pybullet mujoco; do
    evaluate "$engine" PPS-Insert-v0 7700000 insert stiff compliant switch early_switch
    evaluate "$engine" PPS-Track-v0 7800000 track stiff compliant
    evaluate "$engine" PPS-Flush-v0 7900000 flush stiff compliant switch stiff_active
    evaluate "$engine" PPS-Insert-v0 7600000 shipped pretrained stiff  # the shipped policy (trained on PyBullet)
done
python "$here/compare.py" "$here/results"
