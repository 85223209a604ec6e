#!/usr/bin/env bash
# The shipped chain as it was trained: the warm-started base (seed 0), the friction fine-tune (seed 0) and the
# patient asymmetric-critic fine-tune (seed 2), each naming the run folder of the one before.
set -euo pipefail
c=$(dirname "$0")/configs
pps-train --config configs/ppo_insert.yaml --seed 0 --run-dir runs/ppo_insert_base --no-progress
pps-train --config "$c/ppo_insert_robust.yaml" --seed 0 --run-dir runs/ppo_insert_robust --set init_from=runs/ppo_insert_base --no-progress
pps-train --config "$c/ppo_insert_robust_patient_critic.yaml" --seed 2 --run-dir runs/ppo_insert_robust_patient_critic --no-progress
