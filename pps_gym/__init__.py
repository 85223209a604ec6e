"""pps_gym: analytic model and Gymnasium environments of a reconfigurable 3-PPS parallel manipulator."""

__version__ = "0.1.0"
