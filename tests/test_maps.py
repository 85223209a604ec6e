import numpy as np

from pps_gym.maps import main


def test_pps_maps_writes_figures_data_and_report(tmp_path):
    assert main(["--out", str(tmp_path), "--n-workspace", "3"]) == 0
    for name in ("gci", "gpi", "gsi", "gci_fro", "gci_si", "lateral_compliance"):
        assert (tmp_path / "figures" / f"{name}.png").stat().st_size > 10_000
    gci = np.loadtxt(tmp_path / "data" / "gci.csv", delimiter=",", skiprows=1)
    assert gci.shape == (91, 92)
    np.testing.assert_array_equal(gci[:, 0], np.arange(91))  # delta column
    assert np.all(gci[0, 1:] == 0) and np.all(gci[:, 1] == 0)
    report = (tmp_path / "reproduction.md").read_text()
    assert "| GPI maximum (Fig. 6) | 1.7321" in report and "1.73205" in report
    assert "| rank Q, delta = 0 (gamma = 60 deg) | < 6 | 5 |" in report
