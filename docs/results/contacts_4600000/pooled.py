"""Item 2 of the learning issue on the three fresh blocks evaluated with the contact fix, pooled.

Run from the repository root: `.venv/bin/python docs/results/contacts_4600000/pooled.py` (seconds; output in
pooled.txt). Reads the episodes of `pps-eval pretrained stiff compliant switch early_switch --episodes 200
--seed S --workers 2` for S = 4600000, 4900000 and 5000000 (`docs/results/contacts_<S>/episodes.csv`; 4900000
also has a candidate, left out here), as fixed in pooled_rule.md before the third block ran. Prints, per block
and pooled, the shipped policy's mean peak as a share of `stiff`'s with a 95 % percentile-bootstrap interval
(episodes resampled within each block, 5000 resamples), then pps-eval's summary table and target checklist
over the 600 pooled episodes per policy.
"""

from pathlib import Path

import numpy as np
import pandas as pd
from pps_agents.evaluate import summary, targets

BLOCKS = (4600000, 4900000, 5000000)
POLICIES = ("pretrained", "stiff", "compliant", "switch", "early_switch")
HERE = Path(__file__).resolve().parent
RESAMPLES = 5000


def _episodes(block: int) -> pd.DataFrame:
    episodes = pd.read_csv(HERE.parent / f"contacts_{block}" / "episodes.csv")
    episodes = episodes[episodes.policy.isin(POLICIES)]
    order = episodes.policy.map(POLICIES.index)
    return episodes.assign(order=order).sort_values(["order", "seed"]).drop(columns="order")


def _peaks(episodes: pd.DataFrame, policy: str) -> np.ndarray:
    return episodes[episodes.policy == policy].peak_force.to_numpy()


def _ratio(blocks: list[pd.DataFrame], rng: np.random.Generator) -> tuple[float, float, float]:
    """The shipped policy's mean peak over ``stiff``'s, and its bootstrap interval (stratified by block)."""
    shipped = [_peaks(b, "pretrained") for b in blocks]
    stiff = [_peaks(b, "stiff") for b in blocks]
    ratio = np.concatenate(shipped).mean() / np.concatenate(stiff).mean()
    draws = []
    for _ in range(RESAMPLES):
        picks = [rng.integers(0, len(s), len(s)) for s in shipped]  # the same episodes for both policies
        num = np.concatenate([s[p] for s, p in zip(shipped, picks, strict=True)]).mean()
        den = np.concatenate([s[p] for s, p in zip(stiff, picks, strict=True)]).mean()
        draws.append(num / den)
    low, high = np.percentile(draws, [2.5, 97.5])
    return float(ratio), float(low), float(high)


def main() -> None:
    rng = np.random.default_rng(0)
    blocks = [_episodes(b) for b in BLOCKS]
    print("the shipped policy's mean peak / stiff's (95 % bootstrap interval):")
    for block, episodes in zip(BLOCKS, blocks, strict=True):
        ratio, low, high = _ratio([episodes], rng)
        print(f"  seeds {block}-{block + 199}: {ratio:.1%} [{low:.1%}, {high:.1%}]")
    ratio, low, high = _ratio(blocks, rng)
    print(f"  pooled, 600 episodes: {ratio:.1%} [{low:.1%}, {high:.1%}]\n")
    rows = pd.concat(blocks).to_dict("records")
    for row in rows:
        row["trace"] = None
    print(summary(rows))
    print(targets(rows, "pretrained"))


if __name__ == "__main__":
    main()
