#!/usr/bin/env python3
"""Python's overhead per kbc.Controller.step, side by side with the C++ step in one run: the loop of
python/tests/test_controller.py (two lag servos, paper.yaml, 300 samples), timed around each call, and
the same loop in C++ (kbc_python_reference_loop), timed around Controller::step.

    PYTHONPATH=build/release/python python3 python/step_overhead.py build/release/python/tests/kbc_python_reference_loop
"""
import math
import pathlib
import subprocess
import sys
import time

import numpy as np

import kbc

ROOT = pathlib.Path(__file__).resolve().parents[1]
RULES = str(ROOT / "rules" / "paper.yaml")
REPEATS = 20


def python_step_seconds(rules):
    total, calls = 0.0, 0
    for _ in range(REPEATS):
        predictor = kbc.SelfTuningPredictor(axes=2, horizon=1, output_order=1, input_order=1)
        ctl = kbc.Controller(rules, predictor, axes=2, parameters={"eps": 0.01},
                             functions={"ask_operator": lambda axis, side, bound: 2.0 * bound})
        y = np.zeros(2)
        for k in range(300):
            xd = np.array([10.0 * math.sin(2 * math.pi * k / 60.0), 5.0 * math.cos(2 * math.pi * k / 90.0)])
            target = np.array([10.0 * math.sin(2 * math.pi * (k + 1) / 60.0),
                               5.0 * math.cos(2 * math.pi * (k + 1) / 90.0)])
            start = time.perf_counter()
            xr = ctl.step(k, y, xd, target)
            total += time.perf_counter() - start
            calls += 1
            y = np.array([0.9 * y[0] + 0.1 * 2.0 * (xr[0] - y[0]), 0.8 * y[1] + 0.3 * 1.0 * (xr[1] - y[1])])
    return total / calls


def main():
    program = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build/release/python/tests/kbc_python_reference_loop")
    rules = kbc.RuleBase.load(RULES)
    python_us = 1e6 * python_step_seconds(rules)
    out = subprocess.run([program, RULES, str(REPEATS)], capture_output=True, text=True, check=True).stdout
    cpp_us = float([l.split()[1] for l in out.splitlines() if l.startswith("step_us")][0])
    print(f"ctl.step from Python: {python_us:.2f} us per call; Controller::step in C++: {cpp_us:.2f} us; "
          f"Python's overhead: {python_us - cpp_us:.2f} us per call ({REPEATS} x 300 samples, 2 axes)")


if __name__ == "__main__":
    main()
