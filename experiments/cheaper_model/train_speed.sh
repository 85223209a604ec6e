#!/usr/bin/env bash
# Training speed under the mechanism model before the cheaper model (commit d6a68bd, from a git worktree put
# first on PYTHONPATH) and under today's, back to back on the same machine: the first stage of the shipped
# recipe's base config (configs/ppo_insert.yaml, training seed 0) cut to 100 000 env steps, its 300-episode
# warm start included, in alternating rounds (before, today, before, today). Both use today's pps_agents, so
# only the model differs. Writes results/train_speed.csv (round, model, seconds). About 20 min on 2 cores;
# run it alone on the machine.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
before=d6a68bd
tree="$root/out/cheaper_model/before_tree"
rounds=${ROUNDS:-2}
if [ ! -d "$tree" ]; then
    git -C "$root" worktree add --detach "$tree" "$before"
fi
csv="$here/results/train_speed.csv"
echo "round,model,seconds" > "$csv"
for round in $(seq 1 "$rounds"); do
    for model in before today; do
        if [ "$model" = before ]; then src="$tree"; else src="$root"; fi
        run="$root/out/cheaper_model/train_speed_$model"
        rm -rf "$run"
        t0=$(date +%s.%N)
        (cd "$src" && PYTHONPATH="$src" pps-train --config "$root/configs/ppo_insert.yaml" --seed 0 \
            --n-timesteps 100000 --run-dir "$run" --no-progress > "$run.log" 2>&1)
        t1=$(date +%s.%N)
        seconds=$(python3 -c "print(round($t1 - $t0, 1))")
        echo "$round,$model,$seconds" | tee -a "$csv"
    done
done
git -C "$root" worktree remove --force "$tree"
