"""The physics benchmarks measure the models they say they measure."""

import numpy as np

from benchmarks import bench_physics, mujoco_probe
from pps_gym.sim import SimConfig


def test_every_structural_variant_builds_and_steps():
    for variant in bench_physics.structure_variants():
        probe = bench_physics.Probe(variant)
        try:
            assert probe.step_time(5) > 0
            names = set(probe.mech.links)
            assert not names & set(variant.drop)
            bodies = set(probe.mech.bodies.values())
            assert len(bodies) == (1 if variant.one_tree else 3)
        finally:
            probe.close()


def test_the_full_probe_holds_the_home_pose_like_the_simulator():
    """At rest the probe's full model stays where PPSSim's does (same springs, servos and loops)."""
    from pps_gym.sim import PPSSim, ToolSpec

    probe = bench_physics.Probe(bench_physics.Variant("full model"))
    sim = PPSSim(bench_physics.DESIGN, tool=ToolSpec(), scenery=False)  # the probe carries the env's tool
    try:
        probe.step_time(200)
        sim.step(200)
        c = probe.pb.client
        centre = np.array(c.getLinkState(*probe.mech.ref("platform"), computeForwardKinematics=1)[0])
        ours = np.array(sim._pb.client.getLinkState(sim.mech.body, sim.mech.links["platform"])[0])
        np.testing.assert_allclose(centre, ours, atol=1e-6)
    finally:
        probe.close()
        sim.close()


def test_the_mujoco_model_matches_the_compliance_model_and_closes_its_loops():
    row = mujoco_probe.static_compliance(60.0, 20.0, SimConfig())
    ratio = np.asarray(row["ratio"])
    assert np.nanmax(np.abs(ratio - 1.0)) < 0.01
    assert float(row["closure"]) < 1e-6  # m


def test_the_plugin_damping_variant_puts_the_slider_dampers_back_in_the_pd_plugin():
    variant = next(v for v in bench_physics.structure_variants() if v.plugin_damping)
    plugin, full = bench_physics.Probe(variant), bench_physics.Probe(bench_physics.Variant("full model"))
    try:
        sliders = {"slider_1", "slider_2", "slider_3"}
        assert sliders <= set(plugin.pd_joints) and not sliders & set(full.pd_joints)
        assert len(full.pd_joints) == len(plugin.pd_joints) - 3 == 6  # the six springs stay
    finally:
        plugin.close()
        full.close()
