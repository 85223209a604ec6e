"""Training, scripted baselines and evaluation for pps_gym (depends on pps_gym, never the reverse)."""
