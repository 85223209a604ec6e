# Set-up is part of every target: a fresh machine needs only Python 3.11 and make.
PYTHON ?= python3.11
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed

.PHONY: demo test lint bench reproduce validate baselines train install clean

# torch first, pinned to the CPU build on disk: a bare `torch` requirement would fetch a CUDA build.
$(STAMP): pyproject.toml
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet torch==2.13.0
	$(PY) -m pip install --quiet -e ".[sim,train,dev]"
	touch $(STAMP)

install: $(STAMP)

## demo: the main job on defaults: the paper reproduction into out/demo, then the scripted shape
## policies on 10 seeded PPS-Insert-v0 episodes each (about 1 min)
demo: $(STAMP)
	$(PY) -m pps_gym.maps --out out/demo
	$(PY) -m agents.baselines --episodes 10

## test: lint, type-check the core, run the test suite
test: $(STAMP)
	$(VENV)/bin/ruff check pps_gym agents tests benchmarks
	$(VENV)/bin/mypy
	$(PY) -m pytest -q

lint: $(STAMP)
	$(VENV)/bin/ruff check pps_gym agents tests benchmarks
	$(VENV)/bin/ruff format --check pps_gym agents tests benchmarks

## bench: speed figures (ratios measured in the same run)
bench: $(STAMP)
	$(PY) -m benchmarks.run

## reproduce: regenerate docs/reproduction.md, docs/figures and docs/data
reproduce: $(STAMP)
	$(PY) -m pps_gym.maps --out docs

## validate: PyBullet model against the analytic core, into docs/validation (about 1 min)
validate: $(STAMP)
	$(PY) -m pps_gym.sim.validate --out docs/validation

## baselines: the three scripted shape policies on 200 seeded episodes (about 10 min)
baselines: $(STAMP)
	$(PY) -m agents.baselines --episodes 200

## train: PPO on PPS-Insert-v0 from configs/ppo_insert.yaml into runs/ (2 M steps: hours on 2 cores)
train: $(STAMP)
	$(PY) -m agents.train --run-dir runs/ppo_insert

clean:
	rm -rf out runs .pytest_cache .ruff_cache .mypy_cache
