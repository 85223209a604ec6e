# Learned policies at two designs: the shipped recipe (configs/ppo_insert_recipe.yaml) on the paper's
# index-optimal tilt, gamma = 90 deg (the GCI and GPI are highest along the whole gamma = 90 ridge, whatever the
# shape the policy picks), over training seeds 0-2. Its counterpart at the study's task-optimal tilt, gamma = 60
# deg (where the positioning/contact Pareto front lies, and the default design), is the recipe over seeds of
# experiments/recipe_seeds. Both on the held-out episodes 6100000-6100199, the scripted policies on each robot.
#   pps-sweep experiments/design_study/learned.yaml --out out/design_learned --records experiments/design_study/results/learned
base_config: ppo_insert_recipe.yaml
seeds: [0, 1, 2]
variants:
  gamma_90:
    env_kwargs.design: {gamma: 1.5707963267948966}
cpus_per_trial: 1   # two trials at once: make bench had 2 processes at 1.69x one, PPO on 2 workers at 1.14x
max_failures: 2
evaluation: {episodes: 200, seed: 6100000}
