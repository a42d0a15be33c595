"""Shared fixtures: the paper's lambda, a Response builder for metric tests, and closing figures after each test."""

import sys

import numpy as np
import pytest

import rovlib as rl


@pytest.fixture
def lam():
    """The paper's FLC gain, 0.1 1/s."""
    return 0.1


def build_response(t, z, *, vehicle=rl.SIRI, u_cmd=None, r=None, reference=None, w=None):
    """A `Response` from a depth history (speed `w`, by default by finite differences), for tests of the metrics."""
    t = np.asarray(t, dtype=float)
    z = np.asarray(z, dtype=float)
    u_cmd = np.zeros_like(t) if u_cmd is None else np.asarray(u_cmd, dtype=float)
    r = np.ones_like(t) if r is None else np.asarray(r, dtype=float)
    w = np.gradient(z, t) if w is None else np.asarray(w, dtype=float)
    return rl.Response(t=t, z=z, w=w, u=np.clip(u_cmd, -vehicle.thrust_max, vehicle.thrust_max),
                       u_cmd=u_cmd, r=r, z_measured=z, integral=np.zeros_like(t), vehicle=vehicle,
                       reference=reference)


@pytest.fixture
def make_response():
    """The `build_response` function."""
    return build_response


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
