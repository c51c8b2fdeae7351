"""Benchmarks of uvms-pin: ratios against baselines measured in the same run.

Run ``python -m uvms_pin.benchmarks`` from the repository or ``uvms bench``; see
docs/performance.md. Timing never goes into a test; the suite is smoke-run in the
tests with a tiny repeat count.
"""
