"""Run independent cases through any executor, saving each as it finishes.

A sweep is a list of :class:`Case` (a key and JSON-serializable parameters) and a
picklable function ``fn(case) -> CaseResult``. :func:`run_sweep` submits the cases
that are not yet in the results folder to a :class:`concurrent.futures.Executor`
(local processes by default; a Dask cluster's ``client.get_executor()`` works the
same), shows a tqdm progress bar, and writes every finished case atomically as
``<folder>/<key>.npz`` (its trajectory, with the case parameters and summary in
the metadata). An interrupted sweep loses nothing that finished; running it again
computes only the missing cases.

Resuming trusts nothing it did not check (docs/robustness.md, "Resuming a
study"): a saved file counts as done only when it loads as a valid trajectory
(:meth:`~uvms_pin.sim.Trajectory.load`), its stored parameters equal the case's,
and the sha256 stored with it matches its content (every array, the metadata,
the summary) and the case's parameters. A truncated, empty, corrupt, edited or
foreign file is computed again, and the sweep says so on stderr; it is never
fatal.

Worker processes of :func:`default_executor` end when the process that started
them dies, even by SIGKILL: on Linux ``prctl(PR_SET_PDEATHSIG, SIGKILL)`` in the
worker initializer, and everywhere a watchdog thread that ends the worker once
its parent process is gone (it polls ``os.getppid()`` every
:data:`WATCHDOG_PERIOD` seconds).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import hashlib
import json
import os
import re
import signal
import sys
import threading
import time
from collections.abc import Callable, Collection, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from hydrodynamics import HydrodynamicsError
from uvms_pin.errors import UVMSError
from uvms_pin.sim.trajectory import Trajectory, TrajectoryFileError

__all__ = [
    "CaseInternalError",
    "Case",
    "CaseResult",
    "SweepError",
    "InlineExecutor",
    "run_sweep",
    "load_case",
    "check_case",
    "default_executor",
    "dask_executor",
    "case_checksum",
    "WATCHDOG_PERIOD",
]

WATCHDOG_PERIOD = 0.5
"""Interval [s] at which a worker checks that its parent process is alive."""

_PR_SET_PDEATHSIG = 1

_KEY = re.compile(r"^[A-Za-z0-9_.+-]+$")


class SweepError(UVMSError, RuntimeError):
    """A sweep could not run (bad case keys, missing Dask, a case's project error)."""


class CaseInternalError(RuntimeError):
    """A case function failed with an exception that is not a project error: a bug.

    Not a :class:`UVMSError`, so the command line reports it as an internal error
    (exit status 3, the traceback, the worker's included, in the crash file), apart
    from bad input (a :class:`SweepError`, exit status 1).
    """


@dataclass(frozen=True)
class Case:
    """One independent computation of a sweep.

    Attributes:
        key: File-name-safe unique key (letters, digits, ``_ . + -``).
        params: JSON-serializable parameters; ``fn`` receives the case.
    """

    key: str
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not _KEY.match(self.key):
            raise SweepError(f"case key {self.key!r} must match {_KEY.pattern}")

    @property
    def fingerprint(self) -> str:
        """Canonical JSON of the parameters (what a saved case must match)."""
        return json.dumps(self.params, sort_keys=True)


@dataclass
class CaseResult:
    """What a case function returns.

    Attributes:
        summary: JSON-serializable numbers describing the result.
        trajectory: The simulated trajectory (saved with the summary in its meta).
    """

    summary: dict[str, Any]
    trajectory: Trajectory


class InlineExecutor(Executor):
    """Runs each submitted call at once in this process (serial; for tests and debugging)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        """Run ``fn(*args, **kwargs)`` now and return a finished future."""
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - delivered through the future
            if isinstance(exc, KeyboardInterrupt):
                raise
            future.set_exception(exc)
        return future


def _watch_parent(parent_pid: int) -> None:
    while True:
        if os.getppid() != parent_pid:
            os._exit(1)  # the parent is gone: nobody will read what this worker computes
        time.sleep(WATCHDOG_PERIOD)


def _set_parent_death_signal() -> None:
    """Linux: have the kernel send SIGKILL to this process when its parent dies."""
    if not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):
        pass  # the watchdog thread still ends the worker


def _worker_init(parent_pid: int) -> None:
    """Make this worker end when its parent dies (module docstring)."""
    _set_parent_death_signal()
    if os.getppid() != parent_pid:  # the parent died before prctl took effect
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent_pid,), name="uvms-parent-watchdog",
                     daemon=True).start()


def default_executor(workers: int | None = None) -> Executor:
    """Local processes (``workers`` default: CPU count); ``workers=1`` runs inline.

    The worker processes end when this process dies, even by SIGKILL (module
    docstring). On Linux the death signal is tied to the thread that starts the
    workers (the first ``submit``): submit from a thread that lives as long as
    the pool, e.g. the main thread.

    Raises:
        SweepError: for ``workers`` < 1.
    """
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise SweepError(f"workers must be an integer >= 1, got {workers!r}")
    workers = workers or os.cpu_count() or 1
    if workers == 1:
        return InlineExecutor()
    return ProcessPoolExecutor(max_workers=workers, initializer=_worker_init,
                               initargs=(os.getpid(),))


@contextmanager
def dask_executor(address: str) -> Iterator[Executor]:
    """A ``concurrent.futures`` executor on a Dask distributed cluster.

    Args:
        address: Scheduler address (``tcp://host:8786``), or ``"local"`` for a
            ``LocalCluster`` on this machine.

    Raises:
        SweepError: when ``dask.distributed`` is not installed (``pip install
            'uvms-pin[dask]'``) or the scheduler cannot be reached.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError as exc:
        raise SweepError("the Dask route needs dask.distributed: pip install "
                         "'uvms-pin[dask]'") from exc
    cluster = None
    try:
        if address == "local":
            cluster = LocalCluster(n_workers=os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            client = Client(address, timeout=10)
    except OSError as exc:
        if cluster is not None:
            cluster.close()
        raise SweepError(f"cannot reach the Dask scheduler at {address!r}: {exc}") from exc
    try:
        yield client.get_executor(pure=False)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def case_path(folder: Path, case: Case) -> Path:
    """Where a case's result lives."""
    return Path(folder) / f"{case.key}.npz"


def case_checksum(trajectory: Trajectory, case: Case) -> str:
    """sha256 of a case file's content and its case's parameters (hex).

    Covers every array (name, shape and float64 bytes), the metadata as canonical
    JSON (the summary included) without the checksum itself, and
    :attr:`Case.fingerprint`.
    """
    digest = hashlib.sha256()
    digest.update(case.fingerprint.encode())
    arrays = {name: getattr(trajectory, name) for name in
              ("t", "q", "v", "a", "tau", "kinetic_energy", "potential_energy")}
    arrays.update({f"force_{term}": arr for term, arr in trajectory.forces.items()})
    for name in sorted(arrays):
        array = np.ascontiguousarray(arrays[name], dtype=np.float64)
        digest.update(f"\n{name}{array.shape}\n".encode())
        digest.update(array.tobytes())
    meta = trajectory.stored_meta()
    if isinstance(meta.get("sweep"), dict):
        meta["sweep"].pop("sha256", None)
    digest.update(json.dumps(meta, sort_keys=True).encode())
    return digest.hexdigest()


def _changed(saved: Any, now: Any, name: str = "") -> list[str]:
    """``"key: old then, new now"`` for each parameter that differs (nested keys dotted)."""
    if isinstance(saved, dict) and isinstance(now, dict):
        return [line for key in sorted(set(saved) | set(now), key=str)
                for line in _changed(saved.get(key), now.get(key),
                                     f"{name}.{key}" if name else str(key))]
    if saved == now:
        return []
    return [f"{name or 'params'}: {json.dumps(saved)[:60]} then, {json.dumps(now)[:60]} now"]


def check_case(folder: Path, case: Case,
               summary_keys: Collection[str] = ()) -> tuple[dict[str, Any] | None, str]:
    """The saved summary of ``case`` and "", or None and why it must be computed.

    Args:
        folder: The results folder.
        case: The case.
        summary_keys: Entries the saved summary must have.

    Returns:
        ``(summary, "")`` for a valid saved file; ``(None, "")`` when there is no
        file; ``(None, reason)`` for a damaged, edited or foreign file.
    """
    path = case_path(folder, case)
    if not (path.is_file() or path.is_symlink()):
        return None, ""
    try:
        trajectory = Trajectory.load(path)
    except TrajectoryFileError as exc:
        return None, f"damaged ({exc})"
    sweep = trajectory.meta.get("sweep")
    if not isinstance(sweep, dict):
        return None, "not a case file (no meta['sweep'])"
    if sweep.get("fingerprint") != case.fingerprint:
        changed = _changed(sweep.get("params"), json.loads(case.fingerprint))
        return None, "made with other parameters" + (f" ({'; '.join(changed[:3])})"
                                                     if changed else "")
    if sweep.get("sha256") != case_checksum(trajectory, case):
        return None, "its sha256 does not match its content (edited or damaged)"
    summary = sweep.get("summary")
    if not isinstance(summary, dict):
        return None, "its summary is not a JSON object"
    missing = [key for key in summary_keys if key not in summary]
    if missing:
        return None, f"its summary lacks {missing}"
    return summary, ""


def load_case(folder: Path, case: Case) -> dict[str, Any] | None:
    """The saved summary of ``case``, or None when absent, damaged or made otherwise."""
    return check_case(folder, case)[0]


def _save(folder: Path, case: Case, result: CaseResult) -> None:
    trajectory = result.trajectory
    trajectory.meta["sweep"] = {
        "key": case.key,
        "params": case.params,
        "fingerprint": case.fingerprint,
        "summary": result.summary,
    }
    trajectory.meta["sweep"]["sha256"] = case_checksum(trajectory, case)
    trajectory.save(case_path(folder, case))


def run_sweep(
    cases: Sequence[Case],
    fn: Callable[[Case], CaseResult],
    folder: str | Path,
    *,
    executor: Executor | None = None,
    progress: bool = True,
    desc: str = "cases",
    summary_keys: Collection[str] = (),
) -> dict[str, dict[str, Any]]:
    """Compute every case not yet saved in ``folder`` and return all summaries.

    Args:
        cases: The cases (unique keys).
        fn: Module-level (picklable) function computing one case.
        folder: Results folder; created if needed.
        executor: Where to run; default :func:`default_executor`. The sweep does
            not shut down an executor it was given.
        progress: Show a tqdm bar (cases done, time left) on stderr.
        desc: Label of the bar.
        summary_keys: Entries a saved summary must have to be reused.

    Returns:
        Case key -> summary, in the order of ``cases``.

    Raises:
        SweepError: for duplicate keys or when a case function raises a project error
            (the cases finished before are saved).
        CaseInternalError: when a case function raises any other exception (a bug).
        KeyboardInterrupt: re-raised after cancelling what did not start; finished
            cases are saved.
    """
    folder = Path(folder)
    keys = [c.key for c in cases]
    if len(set(keys)) != len(keys):
        raise SweepError(f"case keys must be unique, got {keys}")
    folder.mkdir(parents=True, exist_ok=True)
    summaries: dict[str, dict[str, Any]] = {}
    todo = []
    for case in cases:
        saved, reason = check_case(folder, case, summary_keys)
        if saved is None:
            todo.append(case)
            if reason:
                tqdm.write(f"{desc}: case file '{case_path(folder, case)}': {reason}; "
                           "computing it again", file=sys.stderr)
        else:
            summaries[case.key] = saved
    own = executor is None
    executor = executor or default_executor()
    bar = tqdm(total=len(cases), initial=len(cases) - len(todo), desc=desc, unit="case",
               disable=not progress, leave=False)
    pending: dict[Future, Case] = {}

    def finish(future: Future) -> None:
        case = pending.pop(future)
        try:
            result = future.result()
        except (UVMSError, HydrodynamicsError) as exc:  # bad input or a diverging case
            raise SweepError(f"case '{case.key}' failed: {exc}") from exc
        except Exception as exc:  # noqa: BLE001 - a bug: kept apart from bad input
            raise CaseInternalError(f"case '{case.key}' failed: {type(exc).__name__}: "
                                    f"{exc}") from exc
        _save(folder, case, result)
        summaries[case.key] = result.summary
        bar.update(1)

    try:
        for case in todo:
            pending[executor.submit(fn, case)] = case
            for future in [f for f in pending if f.done()]:  # save as soon as done
                finish(future)
        for future in as_completed(list(pending)):
            finish(future)
    except BaseException:
        for future in pending:
            future.cancel()
        raise
    finally:
        bar.close()
        if own:
            executor.shutdown(wait=True, cancel_futures=True)
    return {key: summaries[key] for key in keys}
