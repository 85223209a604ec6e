"""Evaluation: seeded rollouts of scripted and trained policies, their reports, robustness grids and media."""
