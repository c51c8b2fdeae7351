"""Sweeps: every finished case saved atomically, resume after interruption, Dask route."""


import numpy as np
import pytest

from uvms_pin.errors import SimulationError
from uvms_pin.sim import Trajectory
from uvms_pin.sweep import (
    Case,
    CaseInternalError,
    CaseResult,
    InlineExecutor,
    SweepError,
    run_sweep,
)

CALLS: list[str] = []


def tiny_case(case: Case) -> CaseResult:
    """A case function that needs no simulation: a 3-sample trajectory."""
    CALLS.append(case.key)
    if case.params.get("interrupt"):
        raise KeyboardInterrupt
    x = float(case.params["x"])
    t = np.array([0.0, 0.5, 1.0])
    z = np.zeros((3, 7))
    z[:, 6] = 1.0
    tr = Trajectory(t=t, q=z, v=np.zeros((3, 6)), a=np.zeros((3, 6)), tau=np.zeros((3, 6)),
                    kinetic_energy=np.zeros(3), potential_energy=x * t)
    return CaseResult(summary={"x": x, "square": x * x}, trajectory=tr)


def failing_case(case: Case) -> CaseResult:
    raise SimulationError("boom")


def buggy_case(case: Case) -> CaseResult:
    raise ZeroDivisionError("a bug")


def test_sweep_saves_every_case_and_resumes_after_interrupt(tmp_path):
    CALLS.clear()
    cases = [Case(f"c{i}", {"x": i}) for i in range(5)]
    interrupted = [*cases[:2], Case("c2", {"x": 2, "interrupt": True}), *cases[3:]]
    with pytest.raises(KeyboardInterrupt):
        run_sweep(interrupted, tiny_case, tmp_path, executor=InlineExecutor(), progress=False)
    assert sorted(p.name for p in tmp_path.glob("*.npz")) == ["c0.npz", "c1.npz"]
    assert not list(tmp_path.glob("*.tmp"))
    CALLS.clear()
    summaries = run_sweep(cases, tiny_case, tmp_path, executor=InlineExecutor(), progress=False)
    assert CALLS == ["c2", "c3", "c4"]  # c0 and c1 were not computed again
    assert [s["square"] for s in summaries.values()] == [0, 1, 4, 9, 16]
    saved = Trajectory.load(tmp_path / "c3.npz")
    assert saved.meta["sweep"]["summary"] == {"x": 3.0, "square": 9.0}
    np.testing.assert_allclose(saved.potential_energy, [0, 1.5, 3])


def test_changed_parameters_are_recomputed(tmp_path):
    CALLS.clear()
    run_sweep([Case("a", {"x": 1})], tiny_case, tmp_path, executor=InlineExecutor(),
              progress=False)
    run_sweep([Case("a", {"x": 2})], tiny_case, tmp_path, executor=InlineExecutor(),
              progress=False)
    assert CALLS == ["a", "a"]


def test_failing_case_is_a_sweep_error(tmp_path):
    with pytest.raises(SweepError, match="case 'bad' failed: boom"):
        run_sweep([Case("bad", {})], failing_case, tmp_path, executor=InlineExecutor(),
                  progress=False)


def test_a_bug_in_a_case_is_not_a_sweep_error(tmp_path):
    """A project error is bad input; any other exception is a bug (issue 27)."""
    with pytest.raises(CaseInternalError, match="case 'bug' failed: ZeroDivisionError: a bug"
                       ) as info:
        run_sweep([Case("bug", {})], buggy_case, tmp_path, executor=InlineExecutor(),
                  progress=False)
    assert not isinstance(info.value, SweepError)
    assert isinstance(info.value.__cause__, ZeroDivisionError)


def test_bad_keys():
    with pytest.raises(SweepError, match="must match"):
        Case("a/b")
    with pytest.raises(SweepError, match="unique"):
        run_sweep([Case("a"), Case("a")], tiny_case, "unused", executor=InlineExecutor())


def test_process_pool_route(tmp_path):
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=2) as pool:
        out = run_sweep([Case(f"p{i}", {"x": i}) for i in range(4)], tiny_case, tmp_path,
                        executor=pool, progress=False)
    assert [s["square"] for s in out.values()] == [0, 1, 4, 9]


@pytest.mark.slow
def test_dask_route_with_a_local_cluster(tmp_path):
    import distributed  # the test extra installs it: this route must be exercised
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        out = run_sweep([Case(f"d{i}", {"x": i}) for i in range(4)], tiny_case, tmp_path,
                        executor=client.get_executor(pure=False), progress=False)
    assert [s["square"] for s in out.values()] == [0, 1, 4, 9]
    assert len(list(tmp_path.glob("d*.npz"))) == 4


def test_dask_executor_names_an_unreachable_scheduler(monkeypatch):
    import distributed

    from uvms_pin.errors import UVMSError
    from uvms_pin.sweep import dask_executor

    client = distributed.Client
    timeouts = []

    def quick_client(address, timeout):
        """The library's Client, with 0.5 s to connect instead of the library's 10 s."""
        timeouts.append(timeout)
        return client(address, timeout=0.5)

    monkeypatch.setattr(distributed, "Client", quick_client)
    with pytest.raises(UVMSError, match="127.0.0.1:9"):
        with dask_executor("tcp://127.0.0.1:9"):
            pass
    assert timeouts == [10]  # what the library gives a remote scheduler
