# kbc.sweep against kbc sweep: the same points, on local threads and on a Dask LocalCluster of two
# worker processes; grids over parameters and over any scenario key (the noise seed).
import pytest

import kbc
from conftest import cli_json

GRID = {"K": [0.3, 0.6], "eps": [0.01, 0.05], "plant.noise.seed": [1, 2]}
STEPS = 300


def cli_sweep(path, grid, steps):
    args = ["sweep", path, "--steps", steps, "--jobs", 2]
    for name, values in grid.items():
        args += ["--grid", f"{name}=" + ",".join(kbc.yaml_text(v) for v in values)]
    return cli_json(*args)["points"]


def largest_ms_difference(a, b):
    return max(abs(p["ms_kbc"] - q["ms_kbc"]) for p, q in zip(a, b))


def test_local_threads_equal_kbc_sweep(scenario):
    path = scenario("paper_linear_noise.yaml")
    expected = cli_sweep(path, GRID, STEPS)
    points = kbc.sweep(path, GRID, steps=STEPS, jobs=2)
    assert points == expected
    assert len(points) == 8 and len({p["ms_kbc"] for p in points}) == 8  # every setting, and the seed, matter
    assert [p["settings"] for p in points][:2] == [{"K": 0.3, "eps": 0.01, "plant.noise.seed": 1},
                                                   {"K": 0.3, "eps": 0.01, "plant.noise.seed": 2}]


def test_dask_workers_equal_kbc_sweep(scenario):
    distributed = pytest.importorskip("distributed")
    path = scenario("paper_linear_noise.yaml")
    expected = cli_sweep(path, GRID, STEPS)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        points = kbc.sweep(path, GRID, client=client, steps=STEPS)
        workers = client.run(lambda: __import__("os").getpid())
    assert len(workers) == 2
    print("largest MS difference Dask sweep vs kbc sweep:", largest_ms_difference(points, expected))
    assert points == expected


def test_bad_values_fail_before_anything_runs(scenario):
    path = scenario("paper_linear_sine.yaml")
    with pytest.raises(kbc.LoadError) as error:
        kbc.sweep(path, {"K": [0.5, 7], "eps": [-1]})
    text = str(error.value)
    assert "K" in text and "eps" in text
    with pytest.raises(kbc.LoadError, match="nonesuch"):
        kbc.sweep(path, {"plant.nonesuch": [1]})
    with pytest.raises(ValueError):
        kbc.sweep(path, {})
    with pytest.raises(ValueError):
        kbc.sweep(path, {"K": []})
