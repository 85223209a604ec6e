# The curriculum ablation (configs/sweeps/scratch_ablation.yaml) re-run with the contact fix of 2026-12-18
# (SimConfig.contact_breaking_threshold 0.2 mm), one training seed, on a fresh held-out block: does the
# curriculum still make the difference? The two seeds of scratch_ablation.yaml ran with the stale contacts.
#   pps-sweep configs/sweeps/scratch_ablation_fix.yaml --out out/sweep_scratch_ablation_fix
base_config: ppo_insert_scratch.yaml
n_timesteps: 1000000
seeds: [0]
variants:
  no_curriculum: {curriculum: null}   # the full task from the first step
cpus_per_trial: 2          # one trial on both cores, as scratch_start_shape.yaml's trials ran
max_failures: 2
evaluation: {episodes: 200, seed: 5100000}   # fresh on 2026-12-18
baseline: no_curriculum
