#!/usr/bin/env bash
# Time `pip install .` in a fresh venv and the first `uvms paper` after it (issue 13:
# targets <= 180 s and <= 15 s on a 2-core machine); the second `uvms paper` is printed
# too, for comparison (its caches warm). docs/performance.md, "Install and first run".
#
#   bash uvms_pin/benchmarks/install_time.sh [CHECKOUT]   # default: the checkout of this script
#
# The committed tree (git archive HEAD) is installed with --no-cache-dir into a new
# venv in a temporary folder (removed at the end), as on a machine that never built
# it; pip still reads the package index configured on this machine. PYTHON picks the
# interpreter (default: python3). Run it on a quiet machine: the load average is printed.
set -euo pipefail

repo="$(cd "${1:-$(dirname "$0")/../..}" && pwd)"
python="${PYTHON:-python3}"
work="$(mktemp -d -t uvms-install.XXXXXX)"
trap 'rm -rf "$work"' EXIT

now() { date +%s.%N; }
seconds() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
verdict() { awk -v t="$1" -v g="$2" 'BEGIN { print (t <= g) ? "met" : "not met" }'; }

mkdir -p "$work/src"
git -C "$repo" archive HEAD | tar -x -C "$work/src"
"$python" -m venv "$work/venv"
echo "machine: $(nproc) cores, $("$python" --version 2>&1), $(c++ --version | head -n 1)"
echo "commit: $(git -C "$repo" rev-parse --short HEAD); load average before: $(cut -d' ' -f1-3 /proc/loadavg)"

start="$(now)"
"$work/venv/bin/python" -m pip install --no-cache-dir --quiet "$work/src" \
    > "$work/pip.log" 2>&1 || { tail -n 30 "$work/pip.log" >&2; exit 1; }
install_s="$(seconds "$start" "$(now)")"

cd "$work"
start="$(now)"
"$work/venv/bin/uvms" paper --out "$work/paper1" --quiet > /dev/null
first_s="$(seconds "$start" "$(now)")"
start="$(now)"
"$work/venv/bin/uvms" paper --out "$work/paper2" --quiet > /dev/null
second_s="$(seconds "$start" "$(now)")"

echo "pip install .: ${install_s} s (target <= 180 s: $(verdict "$install_s" 180))"
echo "first uvms paper: ${first_s} s wall (target <= 15 s: $(verdict "$first_s" 15))"
echo "second uvms paper: ${second_s} s wall (for comparison)"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
