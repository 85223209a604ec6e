# Set-up is part of every target: a fresh machine needs only Python 3.11 and make.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test lint bench profile-train fuzz media sweep-seeds sweep-warm-start sweep-scratch sweep-scratch-seeds sweep-scratch-target sweep-scratch-force sweep-scratch-start-shape sweep-scratch-ablation sweep-scratch-ablation-fix sweep-scratch-pieces-fix sweep-scratch-pose-ablation sweep-scratch-pose-ablation-1m reproduce validate baselines suite-baselines robustness train train-early train-residual train-robust train-robust-clearance train-robust-force train-robust-peak train-robust-patient train-robust-patient-critic train-robust-patient-tight train-robust-tight ship install clean datasets docs

# torch first, pinned to the CPU build on disk: a bare `torch` requirement would fetch a CUDA build.
# Xvfb (Debian's xvfb) is the virtual display of the GUI tests; it is installed when missing (as root).
$(STAMP): pyproject.toml
	command -v Xvfb >/dev/null || (apt-get update -qq && apt-get install -y -qq xvfb >/dev/null)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e ".[sim,train,dev,zoo,sweep,data,docs]"
	touch $(STAMP)

install: $(STAMP)

# the benchmarks' optional peer env (panda-gym), on top of the set-up
BENCH_STAMP := $(VENV)/.installed-bench
$(BENCH_STAMP): $(STAMP)
	$(PY) -m pip install --quiet -e ".[bench]"
	touch $(BENCH_STAMP)

## demo: the main job on defaults: the paper reproduction into out/demo, then the shipped PPO policy
## against the four scripted shape policies on 200 fresh seeded episodes each, report in out/demo/eval
demo: $(STAMP)
	$(PY) -m pps_gym.maps --out out/demo
	$(PY) -m pps_agents.evaluation.cli pretrained stiff compliant switch early_switch --episodes 200 --out out/demo/eval

## test: lint, type-check pps_gym and pps_agents, build the docs with warnings as errors, run the test suite
test: $(STAMP)
	$(VENV)/bin/ruff check pps_gym agents tests benchmarks docs/examples docs/conf.py docs/envpages.py
	$(VENV)/bin/mypy
	$(VENV)/bin/sphinx-build -q -W --keep-going -b html docs out/docs
	$(PY) -m pytest -q --durations=10

## docs: the documentation site into out/docs (open out/docs/index.html)
docs: $(STAMP)
	$(VENV)/bin/sphinx-build -W --keep-going -b html docs out/docs

lint: $(STAMP)
	$(VENV)/bin/ruff check pps_gym agents tests benchmarks docs/examples docs/conf.py docs/envpages.py
	$(VENV)/bin/ruff format --check pps_gym agents tests benchmarks docs/examples docs/conf.py docs/envpages.py

## bench: speed figures (ratios measured in the same run), with panda-gym as the peer env
bench: $(BENCH_STAMP)
	$(PY) -m benchmarks.run

## profile-train: where the time of a short PPO run goes (env physics, overhead, IPC, updates, ...)
profile-train: $(STAMP)
	$(PY) -m benchmarks.profile_train

## sweep-seeds: the default config over 5 training seeds on Ray Tune, into out/sweep_seeds (see the README)
sweep-seeds: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/seeds.yaml --out out/sweep_seeds

## sweep-warm-start: the warm start on and off, 5 seeds each, into out/sweep_warm_start (see the README)
sweep-warm-start: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/warm_start.yaml --out out/sweep_warm_start

## sweep-scratch: PPO from scratch (pose control, curriculum, constant learning rate) over training seeds 1-2, into out/sweep_scratch
sweep-scratch: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch.yaml --out out/sweep_scratch

## sweep-scratch-seeds: PPO from scratch (configs/ppo_insert_scratch.yaml) with every episode at 60 deg, as until 2026-12-17, over training seeds 0-2 at 1 M steps, into out/sweep_scratch_seeds
sweep-scratch-seeds: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_seeds.yaml --out out/sweep_scratch_seeds

## sweep-scratch-target: ablation, the same with the shape action naming the shape to reach (shape_action: target), into out/sweep_scratch_target
sweep-scratch-target: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_target.yaml --out out/sweep_scratch_target

## sweep-scratch-force: ablation, the same with the contact-force penalty five times as heavy (reward_weights.force 1.0), into out/sweep_scratch_force
sweep-scratch-force: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_force.yaml --out out/sweep_scratch_force

## sweep-scratch-start-shape: the from-scratch config as it is (every training episode starting at a random shape in [2, 90] deg, env_kwargs.start_shapes) over training seeds 0-2 at 1 M steps, into out/sweep_scratch_start_shape
sweep-scratch-start-shape: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_start_shape.yaml --out out/sweep_scratch_start_shape

## sweep-scratch-ablation: the from-scratch config with the curriculum off, seeds 0-1, into out/sweep_scratch_ablation
sweep-scratch-ablation: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_ablation.yaml --out out/sweep_scratch_ablation

## sweep-scratch-ablation-fix: the curriculum ablation with the contact fix, seed 0, into out/sweep_scratch_ablation_fix
sweep-scratch-ablation-fix: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_ablation_fix.yaml --out out/sweep_scratch_ablation_fix

## sweep-scratch-pieces-fix: the start-shape and pose-control ablations with the contact fix, seed 0 each, into out/sweep_scratch_pieces_fix
sweep-scratch-pieces-fix: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_pieces_fix.yaml --out out/sweep_scratch_pieces_fix

## sweep-scratch-pose-ablation: the from-scratch config in actuator control, seeds 0-1, 300 000 steps, into out/sweep_scratch_pose_ablation
sweep-scratch-pose-ablation: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_pose_ablation.yaml --out out/sweep_scratch_pose_ablation

## sweep-scratch-pose-ablation-1m: the same at the config's budget, 1 M steps, evaluated on the config's held-out block, into out/sweep_scratch_pose_ablation_1m
sweep-scratch-pose-ablation-1m: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/scratch_pose_ablation_1m.yaml --out out/sweep_scratch_pose_ablation_1m

## fuzz: 1 M physics steps of adversarial input in both control modes, every step checked (about 2 min)
fuzz: $(STAMP)
	$(PY) -m benchmarks.fuzz --physics-steps 1000000

## datasets: Minari datasets of the reference policies, 200 episodes each on seeds 8000000-8000199 (about 5 min),
## where Minari keeps datasets (MINARI_DATASETS_PATH); their sizes and collection rates go to docs/datasets/collection.txt
DATASETS_LOG := docs/datasets/collection.txt
COLLECT := $(VENV)/bin/pps-collect --episodes 200 --seed 8000000 --no-progress --log $(DATASETS_LOG) $(FORCE)
datasets: $(STAMP)
	mkdir -p docs/datasets && rm -f $(DATASETS_LOG)
	$(COLLECT) early_switch --env-id PPS-Insert-v0 --dataset pps/insert-early_switch-v0
	$(COLLECT) pretrained --env-id PPS-Insert-v0 --dataset pps/insert-pretrained-v0
	$(COLLECT) stiff --env-id PPS-Track-v0 --dataset pps/track-stiff-v0
	$(COLLECT) switch --env-id PPS-Flush-v0 --dataset pps/flush-switch-v0

## media: the README's frame and GIF of a shape switch (docs/media), from the shipped policy
media: $(STAMP)
	$(PY) -m pps_agents.evaluation.media --out docs/media

## reproduce: regenerate docs/reproduction.md, docs/figures and docs/data
reproduce: $(STAMP)
	$(PY) -m pps_gym.maps --out docs

## validate: PyBullet model against the analytic core, into docs/validation (about 1 min)
validate: $(STAMP)
	$(PY) -m pps_gym.sim.validate --out docs/validation

## baselines: the three scripted shape policies on 200 seeded episodes (about 10 min)
baselines: $(STAMP)
	$(PY) -m pps_agents.scripted.insert --episodes 200

## suite-baselines: the 200-episode baseline tables of PPS-Track-v0 and PPS-Flush-v0 in the README (about 4 min)
suite-baselines: $(STAMP)
	$(PY) -m pps_agents.evaluation.cli stiff compliant --env-id PPS-Track-v0 --episodes 200 --seed 600000 --out out/baselines_track
	$(PY) -m pps_agents.evaluation.cli stiff compliant switch stiff_active --env-id PPS-Flush-v0 --episodes 200 --seed 620000 --out out/baselines_flush

## robustness: the shipped policy and the scripted ones on a grid of shifted conditions (configs/robustness_insert.yaml)
robustness: $(STAMP)
	$(PY) -m pps_agents.evaluation.robustness configs/robustness_insert.yaml --out out/robustness

## train: the shipped policy from configs/ppo_insert.yaml into runs/ppo_insert (see the README for the time)
train: $(STAMP)
	$(PY) -m pps_agents.ppo.train --run-dir runs/ppo_insert

## train-early: the warm start from early_switch, friction in [0.2, 1.0] (configs/ppo_insert_early.yaml) into runs/ppo_insert_early
train-early: $(STAMP)
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_early.yaml --run-dir runs/ppo_insert_early

## train-residual: PPO corrections of early_switch, priced on the peak force (configs/ppo_insert_residual.yaml) into runs/ppo_insert_residual
train-residual: $(STAMP)
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_residual.yaml --run-dir runs/ppo_insert_residual

## train-robust: fine-tune runs/ppo_insert with friction randomised in [0.2, 1.0] (configs/ppo_insert_robust.yaml) into runs/ppo_insert_robust
train-robust: $(STAMP) runs/ppo_insert/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust.yaml --run-dir runs/ppo_insert_robust

## train-robust-clearance: fine-tune runs/ppo_insert_robust with the hole clearance randomised in 0.2-0.5 mm and friction in [0.2, 1.0] (configs/ppo_insert_robust_clearance.yaml) into runs/ppo_insert_robust_clearance
train-robust-clearance: $(STAMP) runs/ppo_insert_robust/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_clearance.yaml --run-dir runs/ppo_insert_robust_clearance

## train-robust-tight: fine-tune runs/ppo_insert_robust_clearance with four of six clearances at 0.3 mm or tighter (0.15-0.5 mm; configs/ppo_insert_robust_tight.yaml) into runs/ppo_insert_robust_tight
train-robust-tight: $(STAMP) runs/ppo_insert_robust_clearance/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_tight.yaml --run-dir runs/ppo_insert_robust_tight

runs/ppo_insert_robust_clearance/model.zip: | $(STAMP)
	$(MAKE) train-robust-clearance

runs/ppo_insert_robust/model.zip: | $(STAMP)
	$(MAKE) train-robust

runs/ppo_insert/model.zip: | $(STAMP)
	$(MAKE) train

## train-robust-force: fine-tune runs/ppo_insert_robust with the contact-force penalty five times as heavy (reward_weights.force 1.0) and friction in [0.2, 1.0] (configs/ppo_insert_robust_force.yaml) into runs/ppo_insert_robust_force
train-robust-force: $(STAMP) runs/ppo_insert_robust/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_force.yaml --run-dir runs/ppo_insert_robust_force

## train-robust-peak: the clearance fine-tune with the episode's peak contact force priced (reward_weights.peak 4.0; configs/ppo_insert_robust_peak.yaml) into runs/ppo_insert_robust_peak
train-robust-peak: $(STAMP) runs/ppo_insert_robust/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_peak.yaml --run-dir runs/ppo_insert_robust_peak

## train-robust-patient: fine-tune runs/ppo_insert_robust with the discount 0.999 and the peak contact force priced (reward_weights.peak 8.0; configs/ppo_insert_robust_patient.yaml) into runs/ppo_insert_robust_patient, with training seed 2: shipped until the asymmetric critic's run below
train-robust-patient: $(STAMP) runs/ppo_insert_robust/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_patient.yaml --seed 2 --run-dir runs/ppo_insert_robust_patient

## train-robust-patient-tight: the patient fine-tune of runs/ppo_insert_robust with the clearance drawn from 0.15-0.5 mm, four of six at 0.3 mm or tighter (configs/ppo_insert_robust_patient_tight.yaml) into runs/ppo_insert_robust_patient_tight, with training seed 2
train-robust-patient-tight: $(STAMP) runs/ppo_insert_robust/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_patient_tight.yaml --seed 2 --run-dir runs/ppo_insert_robust_patient_tight

## train-robust-patient-critic: the patient fine-tune of runs/ppo_insert_robust with an asymmetric critic that also reads the simulator's state (configs/ppo_insert_robust_patient_critic.yaml) into runs/ppo_insert_robust_patient_critic, with training seed 2: the shipped policy
train-robust-patient-critic: $(STAMP) runs/ppo_insert_robust/model.zip
	$(PY) -m pps_agents.ppo.train --config configs/ppo_insert_robust_patient_critic.yaml --seed 2 --run-dir runs/ppo_insert_robust_patient_critic

## ship: copy a trained run (RUN, default runs/ppo_insert) into agents/pretrained: its model, normalisation,
## config and logs, and the record of its warm start (pretrain.yaml) or of the policy it was fine-tuned from (init_from.yaml)
RUN ?= runs/ppo_insert
SHIPPED := model.zip vecnormalize.pkl config.yaml eval_log.csv
ship:
	mkdir -p agents/pretrained
	rm -f agents/pretrained/pretrain.yaml agents/pretrained/init_from.yaml
	cp $(addprefix $(RUN)/,$(SHIPPED)) $(wildcard $(RUN)/pretrain.yaml $(RUN)/init_from.yaml) agents/pretrained/

clean:
	rm -rf out runs .pytest_cache .ruff_cache .mypy_cache
