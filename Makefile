# Set-up is part of every target: a fresh machine needs only Python 3.11 and make.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test lint docs bench validate reproduce baselines robustness train ship media sweep-seeds datasets design-study fuzz profile-train experiment install clean

# torch first, pinned to the CPU build on disk: a bare `torch` requirement would fetch a CUDA build.
# Xvfb (Debian's xvfb) is the virtual display of the GUI tests; it is installed when missing (as root).
$(STAMP): pyproject.toml
	command -v Xvfb >/dev/null || (apt-get update -qq && apt-get install -y -qq xvfb >/dev/null)
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e ".[sim,mujoco,train,dev,zoo,sweep,data,docs,bench]"
	touch $(STAMP)

install: $(STAMP)

## demo: the main job on defaults: the paper reproduction into out/demo, then the shipped PPO policy
## against the four scripted shape policies on 200 fresh seeded episodes each, report in out/demo/eval
demo: $(STAMP)
	$(VENV)/bin/pps-maps --out out/demo
	$(VENV)/bin/pps-eval pretrained stiff compliant switch early_switch --episodes 200 --out out/demo/eval

## test: lint, type-check pps_gym and pps_agents, build the docs with warnings as errors, run the test suite
## (in two pytest-xdist workers; the tests that start Ray run one after another in one of them: tests/conftest.py)
test: $(STAMP)
	$(VENV)/bin/ruff check $(LINTED)
	$(VENV)/bin/mypy
	$(VENV)/bin/sphinx-build -q -n -W --keep-going -b html docs out/docs
	$(PY) -m pytest -q -n 2 --dist loadgroup --durations=10

LINTED := pps_gym agents tests benchmarks docs/examples docs/*.py experiments

## lint: ruff's checks and its formatting check
lint: $(STAMP)
	$(VENV)/bin/ruff check $(LINTED)
	$(VENV)/bin/ruff format --check $(LINTED)

## docs: the documentation site into out/docs (open out/docs/index.html)
docs: $(STAMP)
	$(VENV)/bin/sphinx-build -n -W --keep-going -b html docs out/docs

## bench: speed figures (ratios measured in the same run), with panda-gym as the peer env
bench: $(STAMP)
	$(PY) -m benchmarks.run

## profile-train: where the time of a short PPO run goes (env physics, overhead, IPC, updates, ...)
profile-train: $(STAMP)
	$(PY) -m benchmarks.profile_train --out docs/benchmarks/profile_train.txt

## validate: the engine's model (ENGINE=pybullet, the default, or mujoco) against the analytic core, into
## docs/validation (docs/validation/mujoco for MuJoCo; about 1 min)
ENGINE ?= pybullet
validate: $(STAMP)
	$(PY) -m pps_gym.sim.validate --engine $(ENGINE) --out docs/validation$(if $(filter mujoco,$(ENGINE)),/mujoco)

## reproduce: the paper's figures and tables, into docs/reproduction.md, docs/figures and docs/data
reproduce: $(STAMP)
	$(VENV)/bin/pps-maps --out docs

## baselines: the scripted policies of the three tasks and of the docs' contact-task example on 200 seeded
## episodes each, into docs/baselines/<task> (the tables of the docs' tasks and example pages; about 10 min)
BASELINES := $(VENV)/bin/pps-eval --episodes 200 --no-progress
baselines: $(STAMP)
	$(BASELINES) stiff compliant switch early_switch --env-id PPS-Insert-v0 --seed 10000 --out docs/baselines/insert
	$(BASELINES) stiff compliant --env-id PPS-Track-v0 --seed 600000 --out docs/baselines/track
	$(BASELINES) stiff compliant switch stiff_active --env-id PPS-Flush-v0 --seed 620000 --out docs/baselines/flush
	PYTHONPATH=docs/examples $(BASELINES) force position --env-id press_policies:PPS-Press-v0 --seed 640000 --out docs/baselines/press

## robustness: the shipped policy and the scripted ones on a grid of shifted conditions (configs/robustness_insert.yaml)
robustness: $(STAMP)
	$(VENV)/bin/pps-robust configs/robustness_insert.yaml --out out/robustness

## train: the shipped policy's recipe from nothing (configs/ppo_insert_recipe.yaml: three stages, one seed,
## SEED=0 by default) into runs/ppo_insert; RESUME=1 continues an interrupted run; TRAIN_FLAGS go to pps-train
SEED ?= 0
TRAIN_RUN := runs/ppo_insert
train: $(STAMP)
	$(VENV)/bin/pps-train $(if $(RESUME),--resume $(TRAIN_RUN),--config configs/ppo_insert_recipe.yaml --seed $(SEED) --run-dir $(TRAIN_RUN)) $(TRAIN_FLAGS)

## ship: copy a trained run (RUN, default runs/ppo_insert) into agents/pretrained: its model, normalisation,
## config, logs and provenance records (recipe.yaml, pretrain.yaml, init_from.yaml)
RUN ?= $(TRAIN_RUN)
SHIPPED := model.zip vecnormalize.pkl config.yaml eval_log.csv
RECORDS := recipe.yaml pretrain.yaml init_from.yaml
ship:
	mkdir -p agents/pretrained
	rm -f $(addprefix agents/pretrained/,$(RECORDS))
	cp $(addprefix $(RUN)/,$(SHIPPED)) $(wildcard $(addprefix $(RUN)/,$(RECORDS))) agents/pretrained/

## media: the README's frame and GIF of a shape switch (docs/media), from the shipped policy
media: $(STAMP)
	$(PY) -m pps_agents.evaluation.media --out docs/media

## sweep-seeds: the shipped recipe over training seeds 0-2 on Ray Tune (configs/sweeps/seeds.yaml), into out/sweep_seeds;
## the finished trials' records go to experiments/recipe_seeds/results, from where a new machine picks them up
sweep-seeds: $(STAMP)
	$(VENV)/bin/pps-sweep configs/sweeps/seeds.yaml --out out/sweep_seeds --records experiments/recipe_seeds/results

## design-study: the design study (STUDY, default experiments/design_study/grid.yaml) on embedded Ray, then its
## multi-objective search, into DESIGN_OUT (default out/design_study: summary.md, search.md); DESIGN_FLAGS=--resume
## continues one
STUDY ?= experiments/design_study/grid.yaml
DESIGN_OUT ?= out/design_study
design-study: $(STAMP)
	$(VENV)/bin/pps-design $(STUDY) --out $(DESIGN_OUT) $(DESIGN_FLAGS)
	$(VENV)/bin/pps-design $(STUDY) --out $(DESIGN_OUT) --search $(DESIGN_FLAGS)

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

## fuzz: 1 M physics steps of adversarial input in both control modes, every step checked (about 2 min)
fuzz: $(STAMP)
	$(PY) -m benchmarks.fuzz --physics-steps 1000000

## experiment: a study of experiments/ (NAME=<folder>), by its run.sh, with the venv's commands on the PATH
experiment: $(STAMP)
	@test -n "$(NAME)" || (echo "NAME must be one of: $(notdir $(patsubst %/run.sh,%,$(wildcard experiments/*/run.sh)))"; exit 2)
	@test -f experiments/$(NAME)/run.sh || (echo "NAME=$(NAME): no experiments/$(NAME)/run.sh; NAME must be one of: $(notdir $(patsubst %/run.sh,%,$(wildcard experiments/*/run.sh)))"; exit 2)
	PATH="$(CURDIR)/$(VENV)/bin:$$PATH" bash experiments/$(NAME)/run.sh

clean:
	rm -rf out runs .pytest_cache .ruff_cache .mypy_cache
