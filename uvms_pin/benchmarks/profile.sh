#!/usr/bin/env bash
# Profile a forward_dynamics loop and an RK4 simulate with py-spy (native frames too) and
# print the top entries of each (docs/performance.md, "Profile before").
#
#   bash uvms_pin/benchmarks/profile.sh [SECONDS]       # SECONDS of each workload, default 10
#
# Needs py-spy (pip install 'uvms-pin[bench]') and the permission to trace a child
# process (ptrace). UVMS_PROFILE_WORKLOADS picks the workloads (default: both),
# UVMS_PROFILE_RATE the samples per second (default 200), UVMS_PROFILE_TOP the entries
# per list (default 15). The raw profiles are kept in $UVMS_PROFILE_DIR (default: a new
# temporary folder, printed at the end); load one in https://www.speedscope.app or
# flamegraph.pl.
set -euo pipefail

seconds="${1:-10}"
rate="${UVMS_PROFILE_RATE:-200}"   # samples per second (--native pauses the process per sample)
out="${UVMS_PROFILE_DIR:-$(mktemp -d -t uvms-profile.XXXXXX)}"
python="${PYTHON:-python}"
mkdir -p "$out"
command -v py-spy >/dev/null || { echo "profile.sh: py-spy not found (pip install py-spy)" >&2; exit 2; }

for workload in ${UVMS_PROFILE_WORKLOADS:-forward_dynamics simulate}; do
    # py-spy's own progress lines (on stdout and stderr) are dropped; the workload's are kept
    py-spy record --native --rate "$rate" --format raw --output "$out/$workload.txt" -- \
        "$python" -m uvms_pin.benchmarks.profiling run "$workload" --seconds "$seconds" \
        2> >(grep -v '^py-spy> ' >&2) | { grep -v '^py-spy> ' || true; }
    "$python" -m uvms_pin.benchmarks.profiling top "$out/$workload.txt" --top "${UVMS_PROFILE_TOP:-15}"
    echo
done
echo "raw profiles: $out"
