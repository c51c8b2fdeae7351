"""Helpers shared by the tests: random states, small URDF builders, figure checks."""

from __future__ import annotations

import functools

import numpy as np

INERTIAL = (
    '<inertial><origin xyz="{com}"/><mass value="{mass}"/>'
    '<inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{i}"/></inertial>'
)


def random_quaternion(rng: np.random.Generator) -> np.ndarray:
    """Uniform random unit quaternion (x, y, z, w)."""
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def random_state(uvms, rng: np.random.Generator, speed: float = 1.0):
    """(q, v, a) with joint angles inside the limits (or +-pi for unbounded joints)."""
    q = uvms.neutral()
    q[:3] = rng.uniform(-2.0, 2.0, 3)
    q[3:7] = random_quaternion(rng)
    lo = np.maximum(uvms.joint_lower_limits, -np.pi)
    hi = np.minimum(uvms.joint_upper_limits, np.pi)
    q[7:] = rng.uniform(lo, hi)
    v = speed * rng.normal(size=uvms.nv)
    a = rng.normal(size=uvms.nv)
    return q, v, a


def link(name: str, body: str = "", mass: float | None = 1.0, com: str = "0 0 0") -> str:
    """A <link> with an optional inertial block and extra XML inside."""
    inertial = "" if mass is None else INERTIAL.format(com=com, mass=mass, i=0.01)
    return f'<link name="{name}">{inertial}{body}</link>'


def box(size: str = "0.4 0.3 0.2", origin: str = "") -> str:
    return f"<collision>{origin}<geometry><box size=\"{size}\"/></geometry></collision>"


def cylinder(radius: float = 0.05, length: float = 0.3, origin: str = "") -> str:
    return (
        f"<collision>{origin}<geometry><cylinder radius=\"{radius}\" length=\"{length}\"/>"
        "</geometry></collision>"
    )


def sphere(radius: float = 0.1, origin: str = "") -> str:
    return f"<collision>{origin}<geometry><sphere radius=\"{radius}\"/></geometry></collision>"


def joint(name: str, parent: str, child: str, kind: str = "revolute", xyz: str = "0 0 0",
          rpy: str = "0 0 0", axis: str = "0 0 1", limits: str = "-1 1") -> str:
    lo, hi = limits.split()
    limit = (f'<limit lower="{lo}" upper="{hi}" effort="10" velocity="1"/>'
             if kind in ("revolute", "prismatic") else "")
    ax = f'<axis xyz="{axis}"/>' if kind != "fixed" else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/>{ax}{limit}</joint>')


def robot(*parts: str, name: str = "test") -> str:
    return f'<?xml version="1.0"?>\n<robot name="{name}">' + "".join(parts) + "</robot>\n"


def single_body_urdf(collision: str, mass: float = 1.0, com: str = "0 0 0",
                     hydro: str = "") -> str:
    """A URDF with one floating body (no joints)."""
    return robot(link("body", collision + hydro, mass=mass, com=com))


def labelled_ticks(axis) -> list[str]:
    """Tick labels drawn inside a matplotlib axis' view (what a reader sees)."""
    lo, hi = sorted(axis.get_view_interval())
    return [t.get_text() for t, x in zip(axis.get_majorticklabels(), axis.get_majorticklocs())
            if t.get_text() and lo <= x <= hi]


def check_figure_reads(fig) -> None:
    """Every panel has a y label and more than one labelled tick on each axis (a shared x
    axis is labelled once, under the bottom panel), and some panel has a legend."""
    fig.canvas.draw()
    for ax in fig.axes:
        assert ax.get_ylabel() and len(labelled_ticks(ax.yaxis)) > 1, ax.get_title()
        shared = ax.get_shared_x_axes().get_siblings(ax)
        named = [t for t in labelled_ticks(ax.xaxis)
                 if not t.replace("\u2212", "-").lstrip("-").replace(".", "", 1).isdigit()]
        assert any(a.get_xlabel() for a in shared) or named, ax.get_title()  # unit or names
        assert max(len(labelled_ticks(a.xaxis)) for a in shared) > 1, ax.get_title()
    assert any(ax.get_legend() is not None for ax in fig.axes)  # what the marks are


def switching_at_half_mm():
    """Term-switching rows at BG = 0.5 mm for the experiments docs/study.md quotes (cached).

    Nominal, added mass off, links neutrally buoyant, arm rigid inertia x2 and the motion
    2x slower, each bracketed by the study's search to its default 2 % (about 50 cases of
    20 s, about 15 s); shared by tests/studies/test_switching.py and tests/test_docs_numbers.py.
    """
    return _switching_at_half_mm()


def _switching_rows():
    from uvms_pin.studies.switching import EXPERIMENTS, run_switching

    names = ("nominal", "added mass off", "links neutrally buoyant (1025 kg/m^3)",
             "arm rigid inertia x2", "motion 2x slower (segments 5 s)")
    experiments = [e for e in EXPERIMENTS if e.name in names]
    assert len(experiments) == len(names)
    return {row.experiment.name: row for row in run_switching(0.0005, experiments)}


_switching_at_half_mm = functools.cache(_switching_rows)


# ------------------------------------------------------------ finite differences (issue 19)
#: Relative step of the central differences: their truncation error is O(step^2) times the
#: third derivative, their round-off O(machine epsilon / step) times the function:
#: balanced near epsilon^(1/3) ~ 6e-6.
FD_STEP = 6e-6


def central_difference_tolerance(step: float, scale: float) -> float:
    """Error bound of a central difference of step ``step`` [unit of x] of a function of size
    ``scale`` that varies on a length of order 1 [unit of x]: ``10 (step^2 + eps / step) scale``.

    The factor 10 covers the constants of both error terms (f'''/6 and the round-off of the
    two evaluations); a wrong derivative is wrong by O(scale), orders of magnitude above it.
    """
    return 10.0 * (step**2 + np.finfo(float).eps / step) * scale


def velocity_jacobian_fd(f, v: np.ndarray, step: float = FD_STEP) -> np.ndarray:
    """d f / d v by central differences, shape (m, nv): column k is
    ``(f(v + h e_k) - f(v - h e_k)) / (2 h)``."""
    v = np.asarray(v, dtype=float)
    columns = []
    for k in range(v.size):
        e = np.zeros_like(v)
        e[k] = step
        columns.append((np.asarray(f(v + e)) - np.asarray(f(v - e))) / (2.0 * step))
    return np.stack(columns, axis=-1)


def configuration_jacobian_fd(f, uvms, q: np.ndarray, step: float = FD_STEP) -> np.ndarray:
    """d f / d q on the manifold by central differences, shape (m, nv): column k is
    ``(f(integrate(q, h e_k)) - f(integrate(q, -h e_k))) / (2 h)``, the derivative along the
    tangent direction e_k (Pinocchio's convention: the vehicle's part is a twist in {0})."""
    columns = []
    for k in range(uvms.nv):
        e = np.zeros(uvms.nv)
        e[k] = step
        columns.append((np.asarray(f(uvms.integrate(q, e)))
                        - np.asarray(f(uvms.integrate(q, -e)))) / (2.0 * step))
    return np.stack(columns, axis=-1)


def sims_script(name: str):
    """The runnable script ``sims/<name>.py`` as a module (sims/ is scripts, not a package)."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "sims" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"sims_script_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
