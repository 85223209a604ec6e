"""The benchmark protocol: its file, its validation, and the checklist pps-eval prints from it."""

import pytest
import yaml
from pps_agents.evaluation.cli import main
from pps_agents.evaluation.protocol import INSERT_PROTOCOL, INSERT_PROTOCOL_FILE, BenchmarkProtocol
from pps_agents.evaluation.report import targets

DEFAULT = yaml.safe_load(INSERT_PROTOCOL_FILE.read_text())


def test_the_insert_protocol_is_its_file():
    assert INSERT_PROTOCOL == BenchmarkProtocol(**DEFAULT)
    assert (INSERT_PROTOCOL.reference, INSERT_PROTOCOL.min_success, INSERT_PROTOCOL.max_env_steps) == (
        "stiff",
        0.97,
        2_000_000,
    )


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"min_success": 1.5}, r"min_success must be in \[0, 1\], got 1.5"),
        ({"max_force_ratio": 0}, r"max_force_ratio must be in \(0, 10\], got 0"),
        ({"min_delta_free": -1}, r"min_delta_free must be in \[0, 90\]"),
        ({"max_delta_contact": "15"}, r"max_delta_contact must be a number in \[0, 90\], got '15'"),
        ({"max_env_steps": 0.5}, r"max_env_steps must be an integer >= 1"),
        ({"reference": "gentle"}, r"reference must be one of PPS-Insert-v0's scripted policies .*'gentle'"),
        ({"env_id": "PPS-Track-v0", "reference": "stiff"}, r"reports the contact phase .*\['PPS-Insert-v0'[,\]]"),
        ({"extra": 1}, r"must have the keys \['env_id', 'reference'"),
    ],
)
def test_bad_protocol_files_name_the_key_and_its_range(tmp_path, change, match):
    path = tmp_path / "protocol.yaml"
    path.write_text(yaml.safe_dump({**DEFAULT, **change}))
    with pytest.raises(ValueError, match=match):
        BenchmarkProtocol.load(path)
    with pytest.raises(ValueError, match="a benchmark protocol file must exist"):
        BenchmarkProtocol.load(tmp_path / "missing.yaml")


def _rows(policy, success, peak, free, contact, n=4):
    return [
        {"policy": policy, "success": i < success * n, "peak_force": peak, "delta_free": free, "delta_contact": contact}
        for i in range(n)
    ]


def test_the_checklist_follows_the_protocols_numbers():
    rows = _rows("pretrained", 0.75, 6.0, 45.0, 4.0) + _rows("stiff", 0.5, 14.0, 60.0, 60.0)
    rows += _rows("switch", 0.5, 12.0, 60.0, 20.0)
    default = targets(rows, "pretrained", INSERT_PROTOCOL)
    assert "- [ ] success >= 97%: 75.0% (missed)" in default
    assert "- [x] mean peak contact force <= 50% of stiff's: 6.0 N vs 7.0 N" in default
    lenient = BenchmarkProtocol(**{**DEFAULT, "min_success": 0.7, "max_force_ratio": 0.4})
    report = targets(rows, "pretrained", lenient)
    assert "- [x] success >= 70%: 75.0%" in report
    assert "- [ ] mean peak contact force <= 40% of stiff's: 6.0 N vs 5.6 N" in report and report.count("(missed)") == 1
    other = BenchmarkProtocol(**{**DEFAULT, "reference": "switch", "min_delta_free": 50.0})
    report = targets(rows, "pretrained", other)
    assert "of switch's: 6.0 N vs 6.0 N" in report and "- [ ] free-space mean delta >= 50 deg: 45.0 deg" in report


@pytest.mark.parametrize(
    ("policies", "change", "match"),
    [
        (["pretrained", "stiff", "--env-id", "PPS-Flush-v0"], {}, "is a protocol of PPS-Insert-v0, not of --env-id"),
        (["pretrained", "switch"], {}, "evaluate at least one trained policy and 'stiff'"),
        (["stiff", "switch"], {}, "evaluate at least one trained policy and 'stiff'"),
    ],
)
def test_pps_eval_refuses_a_protocol_that_does_not_fit_before_any_episode(tmp_path, capsys, policies, change, match):
    path = tmp_path / "protocol.yaml"
    path.write_text(yaml.safe_dump({**DEFAULT, **change}))
    with pytest.raises(SystemExit):
        main([*policies, "--episodes", "1", "--out", str(tmp_path / "out"), "--targets", str(path)])
    assert match in capsys.readouterr().err and not (tmp_path / "out").exists()
