"""Run independent cases through any executor, saving each as it finishes.

A sweep is a list of :class:`Case` (a key and JSON-serializable parameters) and a
picklable function ``fn(case) -> CaseResult``. :func:`run_sweep` submits the cases
that are not yet in the results folder to a :class:`concurrent.futures.Executor`
(local processes by default; a Dask cluster's ``client.get_executor()`` works the
same), shows a tqdm progress bar, and writes every finished case atomically as
``<folder>/<key>.npz`` (its trajectory, with the case parameters and summary in
the metadata). An interrupted sweep loses nothing that finished; running it again
computes only the missing cases (a file counts as done when its stored
parameters equal the case's).
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tqdm import tqdm

from uvms_pin.errors import UVMSError
from uvms_pin.sim.trajectory import Trajectory, TrajectoryFileError

__all__ = [
    "Case",
    "CaseResult",
    "SweepError",
    "InlineExecutor",
    "run_sweep",
    "load_case",
    "default_executor",
    "dask_executor",
]

_KEY = re.compile(r"^[A-Za-z0-9_.+-]+$")


class SweepError(UVMSError, RuntimeError):
    """A sweep could not run (bad case keys, missing Dask, failing case function)."""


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


def default_executor(workers: int | None = None) -> Executor:
    """Local processes (``workers`` default: CPU count); ``workers=1`` runs inline."""
    workers = workers or os.cpu_count() or 1
    return InlineExecutor() if workers == 1 else ProcessPoolExecutor(max_workers=workers)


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


def load_case(folder: Path, case: Case) -> dict[str, Any] | None:
    """The saved summary of ``case``, or None when absent or made with other parameters."""
    path = case_path(folder, case)
    if not path.is_file():
        return None
    try:
        meta = Trajectory.load(path).meta
    except TrajectoryFileError:
        return None
    sweep = meta.get("sweep", {})
    if sweep.get("fingerprint") != case.fingerprint:
        return None
    return sweep.get("summary")


def _save(folder: Path, case: Case, result: CaseResult) -> None:
    trajectory = result.trajectory
    trajectory.meta["sweep"] = {
        "key": case.key,
        "params": case.params,
        "fingerprint": case.fingerprint,
        "summary": result.summary,
    }
    trajectory.save(case_path(folder, case))


def run_sweep(
    cases: Sequence[Case],
    fn: Callable[[Case], CaseResult],
    folder: str | Path,
    *,
    executor: Executor | None = None,
    progress: bool = True,
    desc: str = "cases",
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

    Returns:
        Case key -> summary, in the order of ``cases``.

    Raises:
        SweepError: for duplicate keys or when a case function fails (the cases
            finished before are saved).
        KeyboardInterrupt: re-raised after cancelling what did not start; finished
            cases are saved.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    keys = [c.key for c in cases]
    if len(set(keys)) != len(keys):
        raise SweepError(f"case keys must be unique, got {keys}")
    summaries: dict[str, dict[str, Any]] = {}
    todo = []
    for case in cases:
        saved = load_case(folder, case)
        if saved is None:
            todo.append(case)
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
        except Exception as exc:
            raise SweepError(f"case '{case.key}' failed: {exc}") from exc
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
