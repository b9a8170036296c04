# examples/sweep_surface.py runs headless (Agg) on a small Dask cluster and writes its PNG.
import os
import pathlib
import subprocess
import sys


def test_sweep_surface_example(source_dir, tmp_path):
    out = tmp_path / "surface.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, str(source_dir / "examples" / "sweep_surface.py"), "--out", str(out),
                           "--steps", "300", "--points", "4", "--workers", "2"],
                          capture_output=True, text=True, env=env, timeout=240)
    assert done.returncode == 0, done.stdout + done.stderr
    assert out.stat().st_size > 10000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "best" in done.stdout
