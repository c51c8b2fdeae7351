"""Workloads for a sampling profiler, and the top entries of its collapsed stacks.

``uvms_pin/benchmarks/profile.sh`` runs ``py-spy record --native --format raw`` on the two
workloads of this module and prints :func:`top_entries` of each:

* ``python -m uvms_pin.benchmarks.profiling run forward_dynamics --seconds 10``: single
  ``UVMS.forward_dynamics`` calls on the bundled UVMS (all terms, a 0.5 m/s current),
  cycling over 64 random states;
* ``python -m uvms_pin.benchmarks.profiling run simulate --seconds 10``: RK4 ``simulate``
  runs of 1 s at dt = 5 ms, recording only the end (the compiled stepper);
* ``python -m uvms_pin.benchmarks.profiling run simulate_recording --seconds 10``: the same
  runs recording every step (``output_dt = dt``: the compiled stepper and the
  recording batch);
* ``python -m uvms_pin.benchmarks.profiling top FILE --top 15``: the frames with the most
  samples at the top of the stack (self) and anywhere in it (inclusive).

A py-spy raw file has one line per distinct stack, ``frame;frame;...;leaf COUNT``,
outermost frame first; a Python frame reads ``function (file:line)``, a native one
``symbol (library)`` or ``0xADDRESS (library)`` when the symbol is unknown.
"""

from __future__ import annotations

import argparse
import re
import sys
import time
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

__all__ = ["WORKLOADS", "run_workload", "profiled_loop", "read_stacks", "top_entries",
           "format_top", "main"]

WORKLOADS = ("forward_dynamics", "simulate", "simulate_recording")

_LINE = re.compile(r":\d+$")
_ADDRESS = re.compile(r"^0x[0-9a-f]+ ", re.I)


def run_workload(name: str, seconds: float) -> int:
    """Run workload ``name`` for about ``seconds`` [s] of wall time; returns the calls made."""
    from hydrodynamics import Fluid
    from uvms_pin.sim import simulate
    from uvms_pin.system import UVMS

    from .inputs import CURRENT, random_states

    uvms = UVMS.from_urdf(fluid=Fluid(current=CURRENT))
    Q, V, _, TAU = random_states(uvms, 64)
    if name == "forward_dynamics":
        def call(k: int) -> object:
            return uvms.forward_dynamics(Q[k % 64], V[k % 64], TAU[k % 64])
    elif name in ("simulate", "simulate_recording"):
        q0, v0 = uvms.neutral(), 0.2 * np.ones(uvms.nv)
        output_dt = 1.0 if name == "simulate" else 0.005

        def call(k: int) -> object:
            return simulate(uvms, q0, v0, 1.0, dt=0.005, output_dt=output_dt,
                            joint_limits="ignore")
    else:
        raise SystemExit(f"profiling: unknown workload {name!r}; choose from {WORKLOADS}")
    call(0)  # compile and warm up before the clock starts
    return profiled_loop(call, seconds, 100 if name == "forward_dynamics" else 1)


def profiled_loop(call: Callable[[int], object], seconds: float, inner: int) -> int:
    """``call(k)`` for k = 0, 1, ... during ``seconds`` [s]; the frame :func:`top_entries` keeps.

    Only samples whose stack passes through this function count (``top --within``):
    start-up, imports and the warm-up stay out of the profile.
    """
    calls = 0
    stop = time.perf_counter() + seconds
    while time.perf_counter() < stop:
        for _ in range(inner):
            call(calls)
            calls += 1
    return calls


def _without_templates(name: str) -> str:
    """``a::f<T, U<V>>::g<W>`` -> ``a::f<>::g<>``."""
    out, depth = [], 0
    for char in name:
        if char == "<":
            if depth == 0:
                out.append("<>")
            depth += 1
        elif char == ">" and depth:
            depth -= 1
        elif depth == 0:
            out.append(char)
    return "".join(out)


def _frame_key(frame: str) -> str:
    """A frame, shortened: no line number, no template arguments, the library's file name.

    An unresolved native frame becomes its library (``?`` when the address is in no
    library: code compiled at run time, such as numba's); a Pinocchio joint visitor
    (``boost::variant<...>::apply_visitor<...Step...>``) is named by its step.
    """
    name, _, where = frame.rpartition(" (")
    if not name:
        return frame
    where = where.rstrip(")")
    if where.endswith(".so") or ".so." in where:
        where = where.rsplit("/", 1)[-1].split(".cpython-")[0]
    if _ADDRESS.match(frame):
        return f"[unresolved] ({where})"
    if "apply_visitor" in name:
        step = re.search(r"pinocchio::impl::(\w+Step)", name)
        if step:
            return f"joint visitor {step.group(1)} ({where})"
    return f"{_without_templates(name) if '::' in name else name} ({_LINE.sub('', where)})"


def read_stacks(path: str | Path) -> list[tuple[list[str], int]]:
    """``(frames outermost first, samples)`` of each line of a py-spy raw file."""
    stacks = []
    for number, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip():
            continue
        body, _, count = line.rpartition(" ")
        if not body or not count.isdigit():
            raise SystemExit(f"profiling: {path}:{number}: not a py-spy raw line: {line[:80]!r}")
        stacks.append((body.split(";"), int(count)))
    return stacks


def top_entries(stacks: list[tuple[list[str], int]], n: int, within: str = "profiled_loop"
                ) -> tuple[int, list[tuple[str, int]], list[tuple[str, int]]]:
    """``(samples, top n by self samples, top n by inclusive samples)``.

    Only the stacks through a frame whose function is ``within`` count (all if empty);
    the inclusive list starts below it (the frames above it are in every sample).
    """
    own: Counter[str] = Counter()
    inclusive: Counter[str] = Counter()
    total = 0
    for frames, count in stacks:
        keys = [_frame_key(f) for f in frames]
        if within:
            depth = next((i for i, k in enumerate(keys) if k.split(" (")[0] == within), None)
            if depth is None:
                continue
            keys = keys[depth:]
        total += count
        own[keys[-1]] += count
        for key in set(keys[1:] if within else keys):
            inclusive[key] += count
    return total, own.most_common(n), inclusive.most_common(n)


def format_top(title: str, total: int, own: list[tuple[str, int]],
               inclusive: list[tuple[str, int]]) -> str:
    """The two lists as text, with the share of all samples [%]."""
    lines = [f"{title}: {total} samples", "  self    frame"]
    lines += [f"  {100 * c / total:5.1f}%  {k}" for k, c in own]
    lines += ["  total   frame"]
    lines += [f"  {100 * c / total:5.1f}%  {k}" for k, c in inclusive]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m uvms_pin.benchmarks.profiling run|top ...``."""
    parser = argparse.ArgumentParser(
        prog="python -m uvms_pin.benchmarks.profiling",
        description="Profiler workloads and the top entries of a py-spy raw profile.",
        epilog="example: python -m uvms_pin.benchmarks.profiling run simulate --seconds 5")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run one workload (under py-spy)")
    run.add_argument("workload", choices=WORKLOADS, help="what to run: %(choices)s")
    run.add_argument("--seconds", type=float, default=10.0,
                     help="wall time of the workload [s] (default: %(default)s)")
    top = sub.add_parser("top", help="print the top entries of a py-spy raw file")
    top.add_argument("file", help="py-spy output written with --format raw")
    top.add_argument("--top", type=int, default=15,
                     help="entries per list [-] (default: %(default)s)")
    top.add_argument("--within", default="profiled_loop",
                     help="count only stacks through this function, '' for all "
                          "(default: %(default)s, the timed loop of `run`)")
    args = parser.parse_args(argv)
    if args.command == "run":
        if not args.seconds > 0:
            parser.error(f"--seconds must be > 0 [s], got {args.seconds}")
        calls = run_workload(args.workload, args.seconds)
        print(f"{args.workload}: {calls} calls in {args.seconds:g} s", file=sys.stderr)
        return 0
    if args.top < 1:
        parser.error(f"--top must be >= 1, got {args.top}")
    total, own, inclusive = top_entries(read_stacks(args.file), args.top, args.within)
    if not total:
        raise SystemExit(f"profiling: {args.file} holds no samples"
                         + (f" through {args.within}()" if args.within else ""))
    print(format_top(Path(args.file).stem, total, own, inclusive))
    return 0


if __name__ == "__main__":
    sys.exit(main())
