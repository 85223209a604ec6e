"""pps-eval's summary tables computed from made-up episodes: every number in its column, with the success
interval checked against the Wilson score interval's published values."""

from __future__ import annotations

import math

from pps_agents.evaluation.report import summary, wilson_interval

NAN = math.nan


def _contact_row(success: bool, contact: float, peak: float, error_m: float, time: float, free: float,
                 touch: float, switches: int, outcome: str) -> dict:  # fmt: skip
    return {
        "policy": "stiff", "seed": 0, "success": success, "outcome": outcome, "peak_force": peak,
        "mean_contact_force": contact, "rms_contact_force": contact, "positioning_error": error_m,
        "time_to_success": time, "delta_free": free, "delta_contact": touch, "switches": switches, "trace": None,
    }  # fmt: skip


def test_the_wilson_interval_has_its_published_values():
    low, high = wilson_interval(2, 3)
    assert math.isclose(low, 0.2077, abs_tol=1e-4) and math.isclose(high, 0.9385, abs_tol=1e-4)
    assert wilson_interval(3, 3)[1] == 1.0 and wilson_interval(0, 3)[0] == 0.0


def test_a_contact_tasks_row_puts_each_mean_in_its_column():
    rows = [
        _contact_row(True, 2.0, 5.0, 0.001, 1.0, 60.0, 60.0, 0, "success"),
        _contact_row(True, 4.0, 7.0, 0.002, 2.0, 60.0, 50.0, 1, "success"),
        _contact_row(False, 6.0, 12.0, 0.003, NAN, 60.0, NAN, 2, "damage"),
    ]
    table = summary(rows, "PPS-Insert-v0")
    header = table.splitlines()[0]
    assert header == (
        "| policy | episodes | success (95 % CI) | mean / peak contact force (N) | free-space positioning error (mm) "
        "| time to insertion (s) | mean delta free / contact (deg) | switches | failures |"
    )
    # success 2 of 3; mean contact 4.0, mean peak 8.0 N; positioning 2 mm; time over the successes only;
    # the contact shape over the episodes that touched; switches 1 per episode; one damage
    assert "| stiff | 3 | 66.7% (20.8%-93.9%) | 4.0 / 8.0 | 2.00 | 1.50 | 60.0 / 55.0 | 1.0 | damage 1 |" in table


def test_a_metric_tasks_row_puts_each_mean_in_its_column():
    rows = [
        {"policy": "stiff", "seed": 0, "success": True, "steps": 160, "rms_tracking_error": 2.0,
         "max_tracking_error": 5.0, "mean_delta": 60.0, "physics_ok": True, "trace": None},
        {"policy": "stiff", "seed": 1, "success": False, "steps": 80, "rms_tracking_error": 4.0,
         "max_tracking_error": 7.0, "mean_delta": 50.0, "physics_ok": False, "trace": None},
    ]  # fmt: skip
    table = summary(rows, "PPS-Track-v0")
    assert table.splitlines()[0] == (
        "| policy | episodes | success (95 % CI) | RMS tool pose error (mm) | max tool pose error (mm) "
        "| mean delta (deg) | physics faults |"
    )
    assert table.splitlines()[2] == "| stiff | 2 | 50.0% (9.5%-90.5%) | 3.00 | 6.00 | 55.0 | 1 |"
