#!/usr/bin/env python3
"""The held-out gate's own test: tools/heldout_table --check must fail on an axis kbc moved and made
worse, and pass one kbc never moved (coupled) or made better. It runs the table with a stand-in kbc that
prints a fixed summary.json per case name, so each verdict is known in advance.
Usage: heldout_gate.py TOOLS_HELDOUT_TABLE"""
import os
import stat
import subprocess
import sys
import tempfile

FAKE = r'''#!/usr/bin/env python3
import json, os, sys
case = os.path.basename(sys.argv[2])
improvement, augmented = {"worse.yaml": (0.5, 12), "coupled.yaml": (0.9998, 0), "better.yaml": (3.0, 40)}[case]
print(json.dumps({"axes": [{"name": "y", "ms_baseline": 1.0, "ms_kbc": 1.0 / improvement,
                            "improvement": improvement, "augmented_samples": augmented}]}))
'''


def gate(table, directory, *cases):
    done = subprocess.run([sys.executable, table, "--kbc", os.path.join(directory, "kbc"), "--check"] +
                          [os.path.join(directory, c) for c in cases], capture_output=True, text=True)
    return done.returncode, done.stdout


def main():
    table = sys.argv[1]
    failures = 0
    with tempfile.TemporaryDirectory() as directory:
        fake = os.path.join(directory, "kbc")
        with open(fake, "w") as f:
            f.write(FAKE)
        os.chmod(fake, stat.S_IRWXU)
        for case in ("worse.yaml", "coupled.yaml", "better.yaml"):
            open(os.path.join(directory, case), "w").close()
        for cases, expected in ((("better.yaml", "coupled.yaml"), 0), (("better.yaml", "worse.yaml"), 1),
                                (("worse.yaml",), 1), (("coupled.yaml",), 0)):
            code, out = gate(table, directory, *cases)
            verdict = "ok" if code == expected else "WRONG"
            failures += code != expected
            print("%s: %s -> exit %d (expected %d)" % (verdict, " ".join(cases), code, expected))
            if code != expected:
                print(out)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
