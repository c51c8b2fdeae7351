"""The test models, each built once per session and shared by every test that reads it.

A :class:`~uvms_pin.UVMS` is read-only after construction and safe to share between
threads (docs/robustness.md, tests/robust/test_threads.py), so a test that only evaluates
a model takes it from here instead of loading its own:

* ``models.uvms()``: the default bundled model (``urdf/uvms_five_function.urdf``);
* ``models.uvms("bluerov2_heavy_alpha5")``: another bundled model, by its name;
* ``models.uvms("arm6")``: a model of ``tests/data`` (``arm6``, ``branched``, ``shapes``,
  ``damped``, ``rexrov_uuv``, ``tethys_gz``), by its file name without ``.urdf``;
* keyword options are those of :meth:`UVMS.from_urdf` (``fluid=``, ``hydro=``,
  ``locked_joints=``, ``lock_positions=`` ...): each distinct set of options is one more
  cached model (``Fluid`` and ``HydroOptions`` are frozen dataclasses, hashed by value;
  lists and dicts are keyed by their items);
* ``models.kane(...)``: the same for the Kane path (:class:`~uvms_pin.kane.KaneUVMS`).

A test whose subject is the loading itself (an error, a warning, a file it writes, a
file's options) calls ``UVMS.from_urdf`` as before: the warnings of a load are given once.
``pytest --fixtures`` lists the ``bundled`` fixture of tests/conftest.py built from here.
"""

from __future__ import annotations

import functools
from pathlib import Path

DATA = Path(__file__).resolve().parent / "data"

#: The URDF models of tests/data, by name.
TEST_URDFS = {path.stem: path for path in sorted(DATA.glob("*.urdf"))}

#: The models the cross-checks run on: every one of tests/data without plugin blocks.
CHECKED_TEST_MODELS = ("arm6", "branched", "shapes", "damped")


def model_path(name: str | None = None) -> Path:
    """The URDF of a test model: a bundled name (or None for the default), or tests/data's."""
    from uvms_pin.readers import bundled_urdf_path

    if name in TEST_URDFS:
        return TEST_URDFS[name]
    return bundled_urdf_path(name)


class _Items(tuple):
    """A dict's items as a hashable key (turned back into the dict when loading)."""


def _key(options: dict) -> tuple:
    def frozen(value):
        if isinstance(value, dict):
            return _Items(sorted(value.items()))
        return tuple(value) if isinstance(value, list) else value

    return tuple(sorted((name, frozen(value)) for name, value in options.items()))


def _options(key: tuple) -> dict:
    return {name: dict(value) if isinstance(value, _Items) else value for name, value in key}


@functools.cache
def _load(kind: str, name: str | None, key: tuple):
    if kind == "kane":
        from uvms_pin.kane import KaneUVMS as loader
    else:
        from uvms_pin import UVMS as loader
    return loader.from_urdf(model_path(name), **_options(key))


def uvms(name: str | None = None, **options):
    """The test model ``name`` with ``UVMS.from_urdf`` options, built once per session."""
    return _load("uvms", name, _key(options))


def kane(name: str | None = None, **options):
    """The Kane model of the test model ``name`` (``KaneUVMS.from_urdf``), built once."""
    return _load("kane", name, _key(options))
