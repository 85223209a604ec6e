"""Design studies: kinematic indices set against simulated task performance (``pps-design``)."""
