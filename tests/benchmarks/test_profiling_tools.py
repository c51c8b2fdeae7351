"""The profile and install-time tooling of issue 13 (uvms_pin/benchmarks/profiling.py, profile.sh,
install_time.sh)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from uvms_pin.benchmarks.profiling import main, read_stacks, run_workload, top_entries

ROOT = Path(__file__).resolve().parents[2]

RAW = """\
<module> (x.py:1);import_it (y.py:3) 50
<module> (x.py:1);profiled_loop (uvms_pin/benchmarks/profiling.py:80);call (p.py:9);f (s.py:10) 30
<module> (x.py:1);profiled_loop (uvms_pin/benchmarks/profiling.py:81);call (p.py:9);f (s.py:12);\
0x7f00aa (libm.so.6) 10
<module> (x.py:1);profiled_loop (uvms_pin/benchmarks/profiling.py:80);call (p.py:9);\
pinocchio::impl::aba<double, 0, J<A, B>>::run<X> (/a/b/_core.cpython-311-x86_64-linux-gnu.so) 15
<module> (x.py:1);profiled_loop (uvms_pin/benchmarks/profiling.py:80);0x55aa01 (?) 5
"""


@pytest.fixture
def raw(tmp_path):
    path = tmp_path / "fd.txt"
    path.write_text(RAW)
    return path


def test_top_entries_count_only_the_timed_loop(raw):
    total, own, inclusive = top_entries(read_stacks(raw), 10)
    assert total == 60  # the 50 import samples are outside profiled_loop
    assert own == [("f (s.py)", 30), ("pinocchio::impl::aba<>::run<> (_core)", 15),
                   ("[unresolved] (libm.so.6)", 10), ("[unresolved] (?)", 5)]
    inc = dict(inclusive)
    assert inc["call (p.py)"] == 55 and inc["f (s.py)"] == 40  # line numbers merged
    assert "profiled_loop (uvms_pin/benchmarks/profiling.py)" not in inc  # in every sample
    total_all, _, _ = top_entries(read_stacks(raw), 10, within="")
    assert total_all == 110


def test_top_command_prints_shares(raw, capsys):
    assert main(["top", str(raw), "--top", "2"]) == 0
    out = capsys.readouterr().out
    assert "fd: 60 samples" in out and " 50.0%  f (s.py)" in out and "25.0%" in out


def test_bad_files_are_refused_with_one_line(tmp_path):
    bad = tmp_path / "bad.txt"
    bad.write_text("no count here\n")
    with pytest.raises(SystemExit, match=r"bad.txt:1: not a py-spy raw line"):
        main(["top", str(bad)])
    empty = tmp_path / "empty.txt"
    empty.write_text("a (b.py:1) 3\n")
    with pytest.raises(SystemExit, match="holds no samples through profiled_loop"):
        main(["top", str(empty)])


@pytest.mark.parametrize("workload", ["forward_dynamics", "simulate", "simulate_recording"])
def test_workloads_run(workload):
    assert run_workload(workload, 0.05) >= 1


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("py-spy") is None and not (Path(sys.executable).parent
                                                             / "py-spy").exists(),
                    reason="py-spy not installed (the bench and test extras install it)")
def test_profile_script_prints_the_top_entries(tmp_path):
    env = dict(os.environ, UVMS_PROFILE_DIR=str(tmp_path), PYTHON=sys.executable,
               UVMS_PROFILE_RATE="50", UVMS_PROFILE_WORKLOADS="simulate",
               PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}")
    script = ROOT / "uvms_pin" / "benchmarks" / "profile.sh"
    done = subprocess.run(["bash", str(script), "0.3"], env=env,
                          capture_output=True, text=True, timeout=300, cwd=tmp_path)
    if done.returncode != 0 and "ptrace" in done.stderr.lower():
        pytest.skip(f"py-spy may not trace here: {done.stderr.strip()[-200:]}")
    assert done.returncode == 0, done.stderr[-2000:]
    assert "simulate: " in done.stdout and (tmp_path / "simulate.txt").is_file()
    # simulate's compiled loop (it keeps the samples since the array recording)
    assert "self    frame" in done.stdout and "FastDynamics.rk4_record" in done.stdout


def test_install_time_script_parses_and_states_the_issue_targets():
    from uvms_pin.benchmarks.targets import TARGETS

    script = ROOT / "uvms_pin" / "benchmarks" / "install_time.sh"
    assert subprocess.run(["bash", "-n", str(script)]).returncode == 0
    text = script.read_text()
    for name, label, var in (("pip install", "pip install .", "install_s"),
                             ("first uvms paper", "first uvms paper", "first_s")):
        bound = TARGETS[name].bound
        assert f"{label}: ${{{var}}}" in text and f"target <= {bound:g} s" in text, name
        assert f'verdict "${var}" {bound:g})' in text, name  # the verdict uses the same bound
