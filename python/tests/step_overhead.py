#!/usr/bin/env python3
"""Python's overhead per kbc.Controller.step, side by side with the C++ step in one run: the loop of
python/tests/test_controller.py (two lag servos, paper.yaml, 300 samples, repeated), each ctl.step call
timed from Python, and the C++ Controller::step inside it timed by the binding (ctl.step_seconds).
The difference is what Python adds: argument conversion, the numpy result, the call itself.

    PYTHONPATH=build/release/python python3 python/tests/step_overhead.py
"""
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import kbc  # noqa: E402
from test_controller import AXES, LagServo, desired, make_controller  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]
REPEATS = 20


def main():
    rules = kbc.RuleBase.load(str(ROOT / "rules" / "paper.yaml"))
    python_seconds, cpp_seconds, calls = 0.0, 0.0, 0
    for _ in range(REPEATS):
        ctl = make_controller(rules)
        plants = [LagServo(0.9, 0.1, 2.0), LagServo(0.8, 0.3, 1.0)]
        for k in range(300):
            y = np.array([p.y for p in plants])
            xd = np.array([desired(a, k) for a in range(AXES)])
            target = np.array([desired(a, k + 1) for a in range(AXES)])
            start = time.perf_counter()
            xr = ctl.step(k, y, xd, target)
            python_seconds += time.perf_counter() - start
            for a in range(AXES):
                plants[a].step(xr[a])
        cpp_seconds += ctl.step_seconds
        calls += ctl.steps
    python_us, cpp_us = 1e6 * python_seconds / calls, 1e6 * cpp_seconds / calls
    print(f"per step, {calls} steps ({REPEATS} x 300 samples, 2 axes): ctl.step from Python {python_us:.2f} us, "
          f"Controller::step in C++ {cpp_us:.2f} us: Python's overhead {python_us - cpp_us:.2f} us per call")


if __name__ == "__main__":
    main()
