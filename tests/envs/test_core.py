"""``FramePacer``: human-mode frames at most ``render_fps`` per second, on a fake clock (no display, no timing)."""

from __future__ import annotations

import pytest

from pps_gym.envs.core import FramePacer


class FakeClock:
    """A clock that moves only when the code sleeps or the test says work took time, s."""

    def __init__(self) -> None:
        self.now = 100.0
        self.slept: list[float] = []

    def __call__(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.slept.append(seconds)
        self.now += seconds


def _pacer(fps: float = 25.0) -> tuple[FramePacer, FakeClock]:
    clock = FakeClock()
    return FramePacer(fps, clock=clock, sleep=clock.sleep), clock


def test_the_first_frame_does_not_wait():
    pacer, clock = _pacer()
    assert pacer.wait() == 0.0 and clock.slept == [] and pacer.last_frame == 100.0


@pytest.mark.parametrize("work", [0.0, 0.004, 0.010, 0.039])
def test_a_quick_step_is_held_to_one_period_after_the_last_frame(work):
    pacer, clock = _pacer()
    pacer.wait()
    for _ in range(3):
        shown = pacer.last_frame
        clock.now += work
        assert pacer.wait() == pytest.approx(0.04 - work)
        assert pacer.last_frame - shown == pytest.approx(0.04)
    assert clock.slept == pytest.approx([0.04 - work] * 3)


@pytest.mark.parametrize("work", [0.04, 0.041, 0.25])
def test_a_slow_step_is_not_made_slower(work):
    pacer, clock = _pacer()
    pacer.wait()
    clock.now += work
    assert pacer.wait() == 0.0 and clock.slept == []
    assert pacer.last_frame == pytest.approx(100.0 + work)


def test_after_a_slow_step_the_period_counts_from_the_late_frame():
    pacer, clock = _pacer()
    pacer.wait()
    clock.now += 0.5  # a stall: no catching up with a burst of frames afterwards
    pacer.wait()
    clock.now += 0.01
    assert pacer.wait() == pytest.approx(0.03)


def test_the_period_follows_fps():
    pacer, clock = _pacer(fps=10.0)
    pacer.wait()
    clock.now += 0.02
    assert pacer.wait() == pytest.approx(0.08)
