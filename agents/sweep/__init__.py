"""Seed and configuration sweeps on Ray Tune (``pps-sweep``): the driver schedules, reports and aggregates;
every trial is an ordinary pps-train run."""
