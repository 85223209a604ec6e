#!/usr/bin/env bash
# The design study (grid, then the multi-objective search; make design-study), then the shipped recipe at the
# paper's index-optimal tilt over three training seeds (learned.yaml; 1.95 M env steps a seed, about 100 min each
# here, two at a time) and its comparison with the recipe's seeds at the default tilt (learned.py). The trials'
# records are kept in results/learned (an unfinished one with the checkpoint it goes on from), so the learned part
# can span sessions. See README.md.
set -euo pipefail
here=$(dirname "$0")
pps-design "$here/grid.yaml" --out out/design_study "$@"
pps-design "$here/grid.yaml" --out out/design_study --search "$@"
pps-sweep "$here/learned.yaml" --out out/design_learned --records "$here/results/learned" "$@"
python "$here/learned.py"
