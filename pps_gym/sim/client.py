"""The one object that owns a PyBullet client: connection, bodies by name, saved state, close."""

from __future__ import annotations

import contextlib
import ctypes
import ctypes.util
import os
import sys
from collections.abc import Iterator
from typing import Any

import pybullet
from pybullet_utils import bullet_client

from .config import PYBULLET_CONTACT_BREAKING_THRESHOLD

__all__ = ["PyBullet"]


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """Silence the C library's banner ("argv[0]=") that connecting prints to file descriptor 1."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # no real stdout (e.g. captured): nothing to protect
        yield
        return
    sys.stdout.flush()
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as devnull:
            os.dup2(devnull.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


def display_problem() -> str | None:
    """Why PyBullet's GUI cannot open here, or None when it can (as far as can be told beforehand).

    On Linux the GUI needs an X display: without one, PyBullet's ``connect(GUI)`` calls ``exit()``
    inside its C code, ending the Python process with no exception. So check first: ``DISPLAY`` must
    be set and, where libX11 can be loaded, the display must accept a connection.
    """
    if not sys.platform.startswith("linux"):
        return None
    display = os.environ.get("DISPLAY")
    if not display:
        return "DISPLAY is not set"
    name = ctypes.util.find_library("X11")
    if name is None:
        return None  # cannot check; PyBullet will try
    x11 = ctypes.CDLL(name)
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    handle = x11.XOpenDisplay(display.encode())
    if not handle:
        return f"cannot connect to the X display {display!r}"
    x11.XCloseDisplay(handle)
    return None


class _Client(bullet_client.BulletClient):
    """PyBullet's ``BulletClient`` that builds each bound function once: the base class makes a new
    ``functools.partial`` on every attribute access, a few microseconds that the env paid some 40 times a
    step."""

    def __getattr__(self, name: str) -> Any:
        attribute = super().__getattr__(name)
        if name != "disconnect" and callable(attribute):  # disconnect also marks the client closed
            self.__dict__[name] = attribute
        return attribute


class PyBullet:
    """A private PyBullet client (DIRECT by default, GUI on request), never the global one.

    Holds the physics time step ``dt`` (s), the physics steps per control step ``substeps``, the
    bodies by name and one saved state to restore on reset. ``close()`` is idempotent. The solver and
    contact parameters are PyBullet's (:class:`~pps_gym.sim.SimConfig` documents the env's choices).
    """

    def __init__(
        self,
        dt: float,
        substeps: int = 1,
        gui: bool = False,
        solver_iterations: int = 100,
        erp: float = 0.8,
        solver_residual_threshold: float = 1e-7,
        contact_breaking_threshold: float = PYBULLET_CONTACT_BREAKING_THRESHOLD,
    ) -> None:
        if gui and (problem := display_problem()):
            raise RuntimeError(
                f"PyBullet's GUI needs a display, and {problem}: use render_mode='rgb_array' (headless), "
                "or run under a virtual display (xvfb-run)"
            )
        mode = pybullet.GUI if gui else pybullet.DIRECT
        with _quiet_stdout():
            # a 640x480 window: software OpenGL (Xvfb, llvmpipe) renders it in a fraction of the default 1024x768
            options = "--width=640 --height=480" if gui else ""
            self.client: Any = _Client(connection_mode=mode, options=options)
        self.dt = dt
        self.substeps = substeps
        self.gui = gui
        self.bodies: dict[str, int] = {}
        self._state: int | None = None
        self._pd_plugin: int | None = None
        c = self.client
        c.resetSimulation()
        c.setPhysicsEngineParameter(
            fixedTimeStep=dt,
            numSubSteps=0,
            numSolverIterations=solver_iterations,
            erp=erp,
            solverResidualThreshold=solver_residual_threshold,
            contactBreakingThreshold=contact_breaking_threshold,
            deterministicOverlappingPairs=1,
            enableConeFriction=1,
        )
        if gui:
            c.configureDebugVisualizer(pybullet.COV_ENABLE_GUI, 0)
            c.configureDebugVisualizer(pybullet.COV_ENABLE_SHADOWS, 0)

    def update_pd(
        self,
        refs: list[tuple[int, int]],
        positions: list[float],
        velocities: list[float],
        kp: float,
        kd: float,
        max_force: float,
    ) -> None:
        """Move the targets of PD joints (force kp (q* - q) + kd (dq* - dq), capped at ``max_force``) by
        commanding PyBullet's PD plugin directly: ``setJointMotorControl2(..., PD_CONTROL)`` sends the
        same command to the same plugin but first synchronises every body with the plugin (about 0.3 ms
        a call here), this call about 2 us. The plugin's command arguments are 32-bit floats: a target
        lands rounded to 24 bits (within 6e-8 of its value, 15 nm at 0.3 m), the gains and the force cap too.
        The joints must have been put under ``PD_CONTROL`` once after the latest reset (that loads the
        plugin)."""
        c = self.client
        if self._pd_plugin is None:
            self._pd_plugin = int(c.loadPlugin("pdControlPlugin"))  # already loaded: returns its id
        execute, plugin = c.executePluginCommand, self._pd_plugin
        for (body, joint), q, dq in zip(refs, positions, velocities, strict=True):
            execute(plugin, "", [1, body, joint], [q, dq, kd, kp, max_force])  # 1: set, 2: remove

    def save(self) -> None:
        """Save the current world as the state that :meth:`restore` returns to."""
        if self._state is not None:
            self.client.removeState(self._state)
        self._state = self.client.saveState()

    def restore(self, state: int | None = None) -> None:
        """Restore the saved state, or ``state`` (an id from :meth:`save_another`); motor commands are not
        part of a state: resend them."""
        if state is None and self._state is None:
            raise RuntimeError("no state saved: call save() after building the world")
        self.client.restoreState(stateId=self._state if state is None else state)

    def save_another(self) -> int:
        """Save the current world as a further state, beside the one :meth:`restore` returns to; returns
        its id for ``restore(state)``."""
        return int(self.client.saveState())

    def close(self) -> None:
        """Disconnect; calling it again does nothing."""
        if self.client is not None:
            try:
                self.client.disconnect()
            finally:
                self.client = None
                self.bodies.clear()
                self._state = None
