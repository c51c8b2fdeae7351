"""One identification, end to end: read, choose, fit, cross-validate, write.

:func:`run_identify` reads the trials as ``uvms replay`` does, builds the parameter
catalog of the model, picks the fitted set (``--params``, or the default chosen by the
identifiability analysis at the prior, :func:`uvms_pin.identify.fit.choose_determined`),
fits on the training trials, analyses the solution (undetermined parameters are held
at their prior and the fit is repeated without them), optionally cross-validates over
K folds of the training trials (each fold fitted on the others, with the same set of
parameters) and evaluates validation trials; then writes ``identified.urdf``,
``summary.json``, ``report.md`` and the plots (:mod:`uvms_pin.identify.report`).

Every fit is saved in ``DIR/fits/`` under a fingerprint of what it depends on (the
configuration, the trials, the parameters), so an interrupted run resumes where it
stopped. Nothing is written in DIR before every input has been read and checked.
"""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.data.trial import trial_name
from uvms_pin.identify.fit import choose_determined, fit, identifiability
from uvms_pin.identify.model_at import ParametrizedModel, own_center_of_mass
from uvms_pin.identify.parameters import (
    IdentifyError,
    ParameterSpec,
    parameter_catalog,
    select,
    with_bounds,
)
from uvms_pin.identify.problem import Problem, stacked_residuals
from uvms_pin.identify.trials import MIN_SAMPLES, TrialSetup, prepare_trial

__all__ = ["IdentifyConfig", "run_identify", "fold_split"]


@dataclass(frozen=True)
class IdentifyConfig:
    """The options of an identification (the replay's, and the fit's).

    Attributes:
        replay: How the trials are read and simulated (:class:`ReplayConfig`).
        params: Parameter names to fit, or None for the default determined set.
        bounds: ``(name, lower, upper)`` replacing the default bounds (physical units).
        prior_weight: Weight of the regularization toward the priors (0: none).
        sigma_deg: The IMU's noise [deg] (the residuals' scale).
        max_evaluations: Largest number of residual evaluations per fit.
        folds: K of the K-fold cross-validation over the training trials (None: none).
        mocap_weight: Weight of the mocap's roll and pitch rows, where a trial has mocap,
            against the IMU's (0: the IMU alone; the mocap's rigid body need not be
            aligned with the vehicle's axes).
        keep_undetermined: Keep a fitted parameter the data do not determine at its
            fitted value (default: it is held at its prior and the fit repeated).
    """

    replay: Any
    params: tuple[str, ...] | None = None
    bounds: tuple[tuple[str, float, float], ...] = ()
    prior_weight: float = 0.0
    sigma_deg: float = 1.0
    max_evaluations: int = 40
    folds: int | None = None
    keep_undetermined: bool = False
    mocap_weight: float = 0.0


def fold_split(names: Sequence[str], k: int) -> list[list[str]]:
    """K folds of the trials (sorted by name, dealt round-robin)."""
    if not 2 <= k <= len(names):
        raise IdentifyError(f"--folds {k}: need 2 <= K <= the number of training trials "
                            f"({len(names)})")
    order = sorted(names)
    return [order[i::k] for i in range(k)]


def _fingerprint(*parts: Any) -> str:
    text = json.dumps(parts, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class Session:
    """The model, catalog and trials of one run (read once, shared by every fit)."""

    def __init__(self, config: IdentifyConfig, train: Sequence[str], validate: Sequence[str],
                 workers: int | None):
        from uvms_pin.data import read_trial
        from uvms_pin.studies.replay.trial import load_model

        self.config = config
        replay = config.replay
        names = [trial_name(p) for p in [*train, *validate]]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise IdentifyError(f"trial {twice[0]!r} is given twice (a trial is either "
                                "trained on or validated on, once)")
        if "parameters" in names:
            raise IdentifyError("a trial named 'parameters' would overwrite the parameters' "
                                "plot (parameters.png); rename its files")
        self.uvms = load_model(replay.model, replay.package_paths, replay.xacro_args,
                               replay.trust_xacro, replay.locked_joints)
        read = {p: read_trial(p, replay.mapping) for p in [*train, *validate]}
        self.setups: dict[str, TrialSetup] = {}
        for prefix, trial in read.items():
            self.setups[prefix] = prepare_trial(trial, replay, self.uvms)
        self.train = [self.setups[p] for p in train]
        self.validate = [self.setups[p] for p in validate]
        rpy, shift = _measurement_priors(self.uvms, replay)
        vehicle = self.uvms.description.root_link
        catalog = parameter_catalog(
            self.uvms, own_center_of_mass(self.uvms.description.source.text, vehicle),
            clock_shift=shift, imu_rpy=rpy)
        writer = ParametrizedModel(self.uvms, list(catalog.values()))
        self.unwritable = tuple(n for n, s in catalog.items() if not writer.writable(s))
        catalog = {n: s for n, s in catalog.items() if n not in self.unwritable}
        self.catalog = with_bounds(catalog, {n: (lo, hi) for n, lo, hi in config.bounds})
        self.workers = workers
        self._check_shift_range()
        self.data_key = _fingerprint(
            self.uvms.description.source.text, asdict(self.uvms.fluid),
            sorted(self.uvms.locked_joints.items()),
            [[s.name, s.t0, s.duration, list(s.window), _trial_digest(s)]
             for s in [*self.train, *self.validate]])

    def _check_shift_range(self) -> None:
        """Each trial keeps samples at every clock shift of the bounds (trial_residuals)."""
        spec = self.catalog.get("clock_shift")
        if spec is None:
            return
        for setup in [*self.train, *self.validate]:
            lo = max(setup.window[0], setup.t0) + spec.upper
            hi = min(setup.window[1], setup.t0 + setup.duration) + spec.lower
            inside = int(((setup.imu_t >= lo) & (setup.imu_t <= hi)).sum())
            if inside < MIN_SAMPLES:
                raise IdentifyError(
                    f"trial {setup.name}: {inside} IMU samples stay in its window at every "
                    f"clock shift of [{spec.lower:g}, {spec.upper:g}] s (at least "
                    f"{MIN_SAMPLES} needed); narrow it with --bounds clock_shift=LOW:HIGH")

    def chosen(self, names: Sequence[str] | None) -> list[ParameterSpec] | None:
        """The parameters ``--params`` names (None: the default set, chosen later).

        Raises:
            IdentifyError: for an empty list, or a name the model does not offer (one the
                description has no place for is said so).
        """
        if names is None:
            return None
        if names == ("all",):
            return list(self.catalog.values())
        if not names:
            raise IdentifyError("--params: name at least one parameter (or leave it out: "
                                "the data choose)")
        for name in names:
            if name in self.unwritable:
                raise IdentifyError(f"parameter {name!r}: the model's description has no "
                                    "place for its value (a gz-sim link takes its volume and "
                                    "centre of buoyancy from its shapes)")
        return select(self.catalog, names)

    def problem(self, specs: Sequence[ParameterSpec], setups: Sequence[TrialSetup]) -> Problem:
        model = ParametrizedModel(self.uvms, list(self.catalog.values()))
        return Problem(model, self.catalog, specs, setups, dt=self.config.replay.dt,
                       output_dt=self.config.replay.output_dt, sigma_deg=self.config.sigma_deg,
                       mocap_weight=self.config.mocap_weight, workers=self.workers)


def _trial_digest(setup: TrialSetup) -> str:
    """A digest of a trial's data: its IMU samples and its joint motion (200 instants)."""
    times = np.linspace(0.0, setup.duration, 200)
    joints = np.array([setup.motion.positions(t) for t in times])
    return hashlib.sha256(setup.imu_t.tobytes() + setup.imu_deg.tobytes()
                          + setup.rest_quat_xyzw.tobytes() + joints.tobytes()).hexdigest()


def _measurement_priors(uvms: Any, replay: Any) -> tuple[tuple[float, ...], float]:
    """The IMU mounting (rpy [rad], vehicle frame) and clock shift [s] the replay would use."""
    from uvms_pin.readers.rpy import matrix_to_rpy
    from uvms_pin.studies.replay.setup import imu_rotation_in_body

    spec = uvms.measurement
    rpy = tuple(float(a) for a in matrix_to_rpy(imu_rotation_in_body(uvms, spec)))
    if replay.time_shift == "auto":
        raise IdentifyError("time_shift 'auto' is a replay's search; an identification fits "
                            "the clock shift (parameter clock_shift) or takes a number")
    if replay.time_shift is not None:
        shift = float(replay.time_shift)
    else:
        shift = float(spec.clock_shift) if spec.clock_shift is not None else 0.0
    return rpy, shift


def _fit_saved(session: Session, specs: Sequence[ParameterSpec],
               setups: Sequence[TrialSetup], folder: Path, bar: bool) -> dict[str, Any]:
    """A fit of ``specs`` on ``setups``: loaded from ``folder`` when saved, else computed."""
    from uvms_pin._files import atomic_write_text

    key = _fingerprint(session.data_key, asdict(session.config.replay), [s.name for s in setups],
                       [asdict(s) for s in specs], session.config.prior_weight,
                       session.config.mocap_weight,
                       session.config.sigma_deg, session.config.max_evaluations)
    path = folder / f"{key}.json"
    if path.exists():
        return json.loads(path.read_text(encoding="utf-8"))  # type: ignore[no-any-return]
    from tqdm import tqdm

    problem = session.problem(specs, setups)
    with tqdm(total=session.config.max_evaluations, desc=f"fit on {len(setups)} trials",
              unit="sim", disable=not bar, leave=False) as shown:
        def advance(k: int, cost: float) -> None:
            shown.update(1)
            shown.set_postfix(cost=f"{cost:.6g}")

        result = fit(specs, lambda x: stacked_residuals(problem, x), problem.evaluate,
                     prior_weight=session.config.prior_weight,
                     max_evaluations=session.config.max_evaluations, callback=advance)
    ident = identifiability(specs, result.r, result.J)
    doc = {"names": [s.name for s in specs], "x": result.x.tolist(), "cost": result.cost,
           "iterations": result.iterations, "evaluations": result.evaluations,
           "wall_s": result.wall_s, "status": result.status,
           "jacobian_evaluations": problem.counters.jacobians,
           "mean_jacobian_s": float(np.mean(problem.counters.per_call))
           if problem.counters.per_call else None,
           "std": ident.std.tolist(), "determined": list(ident.determined),
           "singular_values": ident.singular_values.tolist(),
           "correlation": ident.correlation.tolist(), "sigma": ident.sigma,
           "residuals": int(result.r.size)}
    folder.mkdir(parents=True, exist_ok=True)
    atomic_write_text(path, json.dumps(doc, allow_nan=False))
    return doc


def _default_set(session: Session, setups: Sequence[TrialSetup]) -> list[ParameterSpec]:
    """The parameters the trials determine at the prior (fit.choose_determined)."""
    specs = list(session.catalog.values())
    problem = session.problem(specs, setups)
    r, J = problem.evaluate(np.zeros(len(specs)))
    return choose_determined(specs, r, J)


def _no_fit(dropped: Sequence[str]) -> dict[str, Any]:
    """The record of a fit of no parameter (none is determined)."""
    return {"names": [], "x": [], "cost": None, "iterations": 0, "evaluations": 0,
            "wall_s": 0.0, "status": "no parameter to fit", "jacobian_evaluations": 0,
            "mean_jacobian_s": None, "std": [], "determined": [], "singular_values": [],
            "correlation": [], "sigma": None, "residuals": 0, "undetermined": list(dropped)}


def identify_on(session: Session, setups: Sequence[TrialSetup], folder: Path,
                say: Callable[[str], None], bar: bool) -> tuple[list[ParameterSpec],
                                                                 dict[str, Any]]:
    """Choose (``--params`` or the default set), fit, and refit without the undetermined.

    Returns the fitted parameters and the fit's record (``undetermined``: tried and held
    at the prior; ``not_chosen``: left out by the default selection at the prior).
    """
    config = session.config
    specs = session.chosen(config.params)
    not_chosen: list[str] = []
    if specs is None:
        say(f"identifiability at the prior over {len(session.catalog)} parameters")
        specs = _default_set(session, setups)
        not_chosen = [n for n in session.catalog if n not in {s.name for s in specs}]
        say(f"the data determine {len(specs)} parameters: {', '.join(s.name for s in specs)}")
    say(f"fitting {len(specs)} parameters on {len(setups)} trials")
    doc = _fit_saved(session, specs, setups, folder, bar) if specs else _no_fit([])
    if not config.keep_undetermined and not all(doc["determined"]):
        dropped = [n for n, ok in zip(doc["names"], doc["determined"]) if not ok]
        say(f"undetermined at the solution, held at the prior: {', '.join(dropped)}")
        specs = [s for s in specs if s.name not in dropped]
        doc = ({**_fit_saved(session, specs, setups, folder, bar), "undetermined": dropped}
               if specs else _no_fit(dropped))
    return specs, {**doc, "not_chosen": not_chosen}


def _quiet(text: str) -> None:
    """A fold's own choices are in its record, not on the terminal."""
    del text


def fold_case(config: IdentifyConfig, train: Sequence[str], held: Sequence[str],
              folder: str, workers: int | None) -> dict[str, Any]:
    """One fold of the cross-validation: choose and fit without ``held``, predict ``held``.

    Module level, its arguments plain data, so that it runs in a Dask worker as in this
    process (the trials are read again there).
    """
    session = Session(config, train, [], workers)
    return _fold(session, list(held), Path(folder), False)


def _fold(session: Session, held: list[str], fits: Path, bar: bool) -> dict[str, Any]:
    by_name = {s.name: s for s in session.train}
    rest = [s for s in session.train if s.name not in held]
    specs, doc = identify_on(session, rest, fits, _quiet, bar)
    problem = session.problem(specs, [by_name[n] for n in held])
    return {"held_out": held, "fit": doc, "prior": problem.rmse(np.zeros(len(specs))),
            "identified": problem.rmse(np.array(doc["x"]))}


def _run_folds(session: Session, train: list[str], folds: list[list[str]], fits: Path,
               say: Callable[[str], None], bar: bool, dask: str | None) -> list[dict[str, Any]]:
    """The folds, in this process or each on a Dask worker (``dask``: its address)."""
    if not folds:
        return []
    if dask is None:
        out = []
        for k, held in enumerate(folds):
            say(f"fold {k + 1}/{len(folds)}: choosing and fitting without {', '.join(held)}")
            out.append(_fold(session, held, fits, bar))
        return out
    from uvms_pin.sweep import dask_executor

    say(f"{len(folds)} folds on the Dask cluster {dask}")
    with dask_executor(dask) as executor:
        futures = [executor.submit(fold_case, session.config, train, held, str(fits),
                                   session.workers) for held in folds]
        return [f.result() for f in futures]


def run_identify(train: Sequence[str], config: IdentifyConfig, out: Path, *,
                 validate: Sequence[str] = (), workers: int | None = None,
                 progress: bool = True, dask: str | None = None) -> dict[str, Any]:
    """Identify on ``train`` (trial prefixes), write the files in ``out``; return the summary.

    ``workers``: threads over the trials of an evaluation; ``dask``: a Dask scheduler's
    address (or ``"local"``) on which the cross-validation's folds run, one per worker.

    Raises:
        IdentifyError: for a parameter unknown, bounds excluding the prior, a trial too
            short or with non-finite logs, bad folds.
        TrialDataError, URDFError: for a trial or model that cannot be read.
    """
    from uvms_pin.identify.report import write_outputs

    def say(text: str) -> None:
        if progress:
            print(f"uvms identify: {text}", flush=True)

    start = time.perf_counter()
    session = Session(config, train, validate, workers)
    session.chosen(config.params)  # an unknown name is refused before anything is written
    folds = fold_split([s.name for s in session.train], config.folds) if config.folds else []
    out.mkdir(parents=True, exist_ok=True)
    fits = out / "fits"
    specs, doc = identify_on(session, session.train, fits, say, progress)
    fold_docs = _run_folds(session, list(train), folds, fits, say, progress, dask)
    summary = write_outputs(session, specs, doc, fold_docs, out, time.perf_counter() - start)
    say(f"wrote {out / 'identified.urdf'}, {out / 'summary.json'}, {out / 'report.md'}")
    return summary
