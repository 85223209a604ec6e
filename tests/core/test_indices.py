import numpy as np
import pytest

from pps_gym.core import Design, Workspace, global_indices, index_maps, jacobian, local_indices


def svd_reference(jac, norm):
    sv = np.linalg.svd(jac, compute_uv=False)
    if norm == "2":
        lci = sv[..., -1] / sv[..., 0]
    else:
        lci = 3.0 / (np.linalg.norm(jac, axis=(-2, -1)) * np.linalg.norm(np.linalg.inv(jac), axis=(-2, -1)))
    return lci, sv[..., -1], 1.0 / sv[..., -1] ** 2


@pytest.mark.parametrize("norm", ["2", "fro"])
def test_local_indices_match_svd(rng, norm):
    jac = rng.normal(size=(2000, 3, 3)) * rng.uniform(0.01, 10, size=(2000, 1, 3))
    got = local_indices(jac, norm=norm, characteristic_length=1.0)
    for g, ref in zip(got, svd_reference(jac, norm), strict=True):
        np.testing.assert_allclose(g, ref, rtol=1e-7)


def test_characteristic_length_scales_rotational_columns(rng):
    jac = rng.normal(size=(10, 3, 3))
    scaled = jac.copy()
    scaled[..., 1:] /= 1e-3
    np.testing.assert_allclose(local_indices(jac, characteristic_length=1e-3).lci, local_indices(scaled).lci)
    with pytest.raises(ValueError, match="characteristic_length must be in"):
        local_indices(jac, characteristic_length=0.0)
    with pytest.raises(ValueError, match="norm must be"):
        local_indices(jac, norm="1")
    with pytest.raises(ValueError, match=r"jac must have shape \(\.\.\., 3, 3\)"):
        local_indices(np.eye(2))


def test_singular_jacobians_give_zero_not_an_exception():
    jac = np.array([[[1.0, 2.0, 3.0], [1.0, 2.0, 3.0], [0.0, 1.0, 0.0]], np.zeros((3, 3))])
    for norm in ("2", "fro"):
        lci, p_min, s_max = local_indices(jac, norm=norm)
        np.testing.assert_array_equal(lci, [0.0, 0.0])
        np.testing.assert_array_equal(p_min, [0.0, 0.0])
        assert np.isinf(s_max).all()


def test_t_and_star_shapes_closed_form():
    """At gamma = 90 deg, psi = theta = 0: J columns orthogonal with norms sqrt(3), a/sqrt(2), a/sqrt(2)."""
    a, length = 0.125, 1e-3
    for delta in (np.pi / 2, np.pi / 3, 0.2):
        jac = jacobian(Design(a, a, delta, np.pi / 2), 0.3, 0.0, 0.0)
        lci, p_min, _ = local_indices(jac, characteristic_length=length)
        # a double eigenvalue: the closed-form eigenvalues are good to ~1e-8 there
        assert lci == pytest.approx(np.sqrt(6) * length / a, rel=1e-7)
        assert p_min == pytest.approx(np.sqrt(3), rel=1e-12)


def test_maps_equal_per_design_global_indices():
    deltas = np.radians([0, 1, 30, 60, 90])
    gammas = np.radians([0, 10, 45, 90])
    ws = Workspace(n_psi=5, n_theta=4)
    maps = index_maps(0.125, deltas, gammas, ws, norm="fro", characteristic_length=1e-3)
    for i, d in enumerate(deltas):
        for j, g in enumerate(gammas):
            ref = global_indices(Design(0.125, 0.125, d, g), ws, norm="fro", characteristic_length=1e-3)
            assert maps.gci[i, j] == pytest.approx(ref.gci, rel=1e-12)
            assert maps.gpi[i, j] == pytest.approx(ref.gpi, rel=1e-12)
            assert maps.gsi[i, j] == pytest.approx(ref.gsi, rel=1e-12)
    # and against the per-point Jacobian for delta > 0
    design = Design(0.125, 0.125, deltas[2], gammas[2])
    psi, theta = ws.grid()
    loc = local_indices(jacobian(design, 0.3, psi, theta), norm="fro", characteristic_length=1e-3)
    assert maps.gci[2, 2] == pytest.approx(loc.lci.mean(), rel=1e-12)


def test_shape_singularity_zeroes_gci_and_gpi():
    maps = index_maps(characteristic_length=1e-3)
    assert maps.gci.shape == (91, 91)
    np.testing.assert_array_equal(maps.gci[0], 0.0)
    np.testing.assert_array_equal(maps.gci[:, 0], 0.0)
    np.testing.assert_array_equal(maps.gpi[0], 0.0)
    np.testing.assert_array_equal(maps.gpi[:, 0], 0.0)
    assert np.isinf(maps.gsi[0]).all() and np.isinf(maps.gsi[:, 0]).all()
    assert np.all(maps.gci[1:, 1:] > 0)
    # GSI grows towards both singular shapes
    assert maps.gsi[1, 45] > maps.gsi[10, 45] > maps.gsi[60, 45]
    assert maps.gsi[45, 1] > maps.gsi[45, 10] > maps.gsi[45, 60]
    assert maps.gpi.max() == pytest.approx(np.sqrt(3), rel=1e-12)


def test_workspace_validation():
    with pytest.raises(ValueError, match="n_psi must be an integer"):
        Workspace(n_psi=0)
    with pytest.raises(ValueError, match="psi_max must be in"):
        Workspace(psi_max=-0.1)
    with pytest.raises(ValueError, match="deltas must be"):
        index_maps(deltas=[2.0])
