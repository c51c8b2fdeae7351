"""What every row of the suite measures on: the current, the random states, MuJoCo if installed."""

from __future__ import annotations

from typing import Any

import numpy as np

from uvms_pin.system import UVMS

CURRENT = (0.5, 0.0, 0.0)


def random_states(uvms: UVMS, n: int, seed: int = 7) -> tuple[np.ndarray, ...]:
    """``n`` random (q, v, a, tau) of ``uvms``, stacked (joints within their limits)."""
    rng = np.random.default_rng(seed)
    Q = np.tile(uvms.neutral(), (n, 1))
    Q[:, :3] = rng.uniform(-2, 2, (n, 3))
    quat = rng.normal(size=(n, 4))
    Q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    lo = np.maximum(uvms.joint_lower_limits, -np.pi)
    hi = np.minimum(uvms.joint_upper_limits, np.pi)
    Q[:, 7:] = rng.uniform(lo, hi, (n, uvms.nv - 6))
    V = rng.normal(size=(n, uvms.nv))
    A = rng.normal(size=(n, uvms.nv))
    TAU = 10 * rng.normal(size=(n, uvms.nv))
    return Q, V, A, TAU


def import_mujoco() -> Any:
    """The ``mujoco`` module, or None when it is not installed."""
    try:
        import mujoco
    except ImportError:
        return None
    return mujoco
