"""The benchmark targets judged over several fresh blocks of episodes, pooled.

Run from the repository root: `.venv/bin/python experiments/shipped_evaluations/pooled.py` (seconds). Reads the
episodes of `pps-eval pretrained stiff compliant switch early_switch --episodes 200 --seed S --workers 2` for
S = 4600000, 4900000 and 5000000 (`results/contacts_<S>/episodes.csv`; 4900000 also has a candidate, left out
here), as fixed in `results/contacts_4600000/pooled_rule.md` before the third block ran. Prints, per block and
pooled, the judged policy's mean peak as a share of `stiff`'s with a 95 % percentile-bootstrap interval
(episodes resampled within each block, 5000 resamples), then pps-eval's summary table and target checklist
over the pooled episodes per policy.

Other blocks and another judged policy: `pooled.py --results critic --blocks 5300000 5400000 5500000 --policy
runs/ppo_insert_robust_patient_critic_s2` reads `results/critic_<S>/episodes.csv` and judges that run (its run
directory must exist: the budget line reads its records); the shipped policy is then shown beside it.
"""

import argparse
from pathlib import Path

import numpy as np
import pandas as pd
from pps_agents.evaluation.protocol import INSERT_PROTOCOL
from pps_agents.evaluation.report import summary, targets
from pps_agents.evaluation.rollouts import read_episodes

BLOCKS = (4600000, 4900000, 5000000)
SCRIPTED = ("stiff", "compliant", "switch", "early_switch")
HERE = Path(__file__).resolve().parent
RESAMPLES = 5000


def _episodes(results: str, block: int, policies: tuple[str, ...]) -> pd.DataFrame:
    episodes = pd.DataFrame(read_episodes(HERE / "results" / f"{results}_{block}" / "episodes.csv"))
    episodes = episodes[episodes.policy.isin(policies)]
    order = episodes.policy.map(policies.index)
    return episodes.assign(order=order).sort_values(["order", "seed"]).drop(columns="order")


def _peaks(episodes: pd.DataFrame, policy: str) -> np.ndarray:
    return episodes[episodes.policy == policy].peak_force.to_numpy()


def _ratio(blocks: list[pd.DataFrame], policy: str, rng: np.random.Generator) -> tuple[float, float, float]:
    """``policy``'s mean peak over ``stiff``'s, and its bootstrap interval (stratified by block)."""
    shipped = [_peaks(b, policy) for b in blocks]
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


def _print_paired(blocks: list[pd.DataFrame], policy: str) -> None:
    """``policy``'s peak minus the shipped policy's on the same episodes: mean and 95 % normal interval."""
    diff = np.concatenate([_peaks(b, policy) - _peaks(b, "pretrained") for b in blocks])  # both sorted by seed
    half = 1.96 * diff.std(ddof=1) / np.sqrt(diff.size)
    print(f"peak minus the shipped policy's, paired over {diff.size} episodes: {diff.mean():+.2f} +- {half:.2f} N\n")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--results", default="contacts", help="folders results/<results>_<block>")
    parser.add_argument("--blocks", type=int, nargs="+", default=list(BLOCKS), help="first seeds of the blocks")
    parser.add_argument("--policy", default="pretrained", help="the policy judged (its name in episodes.csv)")
    args = parser.parse_args(argv)
    policies = tuple(dict.fromkeys([args.policy, "pretrained", *SCRIPTED]))
    rng = np.random.default_rng(0)
    blocks = [_episodes(args.results, b, policies) for b in args.blocks]
    name = "the shipped policy" if args.policy == "pretrained" else args.policy
    print(f"{name}'s mean peak / stiff's (95 % bootstrap interval):")
    for block, episodes in zip(args.blocks, blocks, strict=True):
        ratio, low, high = _ratio([episodes], args.policy, rng)
        print(f"  seeds {block}-{block + 199}: {ratio:.1%} [{low:.1%}, {high:.1%}]")
    ratio, low, high = _ratio(blocks, args.policy, rng)
    pooled = sum(len(_peaks(b, args.policy)) for b in blocks)
    print(f"  pooled, {pooled} episodes: {ratio:.1%} [{low:.1%}, {high:.1%}]\n")
    if args.policy != "pretrained":
        _print_paired(blocks, args.policy)
    rows = pd.concat(blocks).to_dict("records")
    for row in rows:
        row["trace"] = None
    print(summary(rows, "PPS-Insert-v0"))
    print(targets(rows, args.policy, INSERT_PROTOCOL))


if __name__ == "__main__":
    main()
