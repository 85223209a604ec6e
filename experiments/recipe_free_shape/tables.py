"""The tables of this study's README from its committed episodes: ``python experiments/recipe_free_shape/tables.py``."""

from __future__ import annotations

import sys
from pathlib import Path

from pps_agents.evaluation.report import summary
from pps_agents.evaluation.rollouts import read_episodes

RESULTS = Path(__file__).resolve().parent / "results"
TABLES = {
    "stages_dev.csv": "each stage of seeds 1 and 2 on the development episodes 9400200-9400249",
    "stage3_probe_dev.csv": "seed 1's last stage again with free_shape 0.2, same development episodes",
    "baseline_heldout.csv": "the recipe's seeds 0-2 on the held-out episodes 5900000-5900199",
    "free_shape_stages_dev.csv": "the priced recipe's seed 0 after its first two stages, development episodes",
    "heldout_with_scripted.csv": "the priced recipe's seed 0 and the scripted policies, episodes 5900000-5900199",
    "free_shape_and_peak_stages_dev.csv": "both prices from the first stage, seed 0 after its first two stages, "
    "development episodes",
    "free_shape_and_peak_dev_9400300.csv": "both prices, seeds 0-1 after the friction and the last stage, and the "
    "scripted policies, development episodes 9400300-9400499",
    "free_shape_and_peak_heldout_with_scripted.csv": "both prices, seeds 0-1 and the scripted policies, held-out "
    "episodes 6100000-6100199",
}


def main(argv: list[str] | None = None) -> int:
    names = argv if argv else list(TABLES)
    for name in names:
        rows = read_episodes(RESULTS / name)
        print(f"{name}: {TABLES.get(name, '')}\n\n{summary(rows, 'PPS-Insert-v0')}\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
