"""Worker processes of a sweep end when their parent dies, even by SIGKILL.

Before: SIGKILL of `uvms paper` left its workers alive (parent pid 1) for as long
as their case ran.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

SCRIPT = """
import sys, time
import uvms_pin.sweep as sweep

def slow(case):
    time.sleep(60)

if __name__ == "__main__":
    if sys.argv[2] == "watchdog-only":
        sweep._set_parent_death_signal = lambda: None
    sweep.run_sweep([sweep.Case(f"c{i}") for i in range(2)], slow, sys.argv[1],
                    executor=sweep.default_executor(2), progress=False)
"""


def children(pid: int) -> list[int]:
    """Pids whose parent is ``pid`` (from /proc; psutil is not needed)."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def alive(pid: int) -> bool:
    """Running (not gone, not a zombie waiting to be reaped)."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
@pytest.mark.parametrize("mode", ["prctl-and-watchdog", "watchdog-only"])
def test_workers_end_when_the_parent_is_killed(tmp_path, mode):
    script = tmp_path / "sweep_script.py"
    script.write_text(textwrap.dedent(SCRIPT))
    parent = subprocess.Popen([sys.executable, str(script), str(tmp_path / "cases"), mode])
    workers: list[int] = []
    try:
        deadline = time.monotonic() + 120
        while len(workers) < 2 and time.monotonic() < deadline:
            assert parent.poll() is None, "the sweep ended before its workers started"
            workers = children(parent.pid)
            time.sleep(0.2)
        assert len(workers) == 2, f"workers did not start: {workers}"
        time.sleep(1.0)  # the initializers have run
        parent.send_signal(signal.SIGKILL)
        parent.wait(10)
        deadline = time.monotonic() + 5.0
        while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        left = [pid for pid in workers if alive(pid)]
        assert not left, f"workers {left} outlived their parent by 5 s"
    finally:
        if parent.poll() is None:
            parent.kill()
            parent.wait()
        for pid in workers:  # the workers this test started, if they survived
            if alive(pid):
                os.kill(pid, signal.SIGKILL)
