"""kbc.sweep: `kbc sweep` from Python, its points on local threads or on a Dask cluster's workers."""
import json
import math
import os

from . import _kbc


def yaml_text(value):
    """A Python value as the YAML text a --set or --grid value would be: floats exactly (repr
    round-trips), booleans as true/false, strings as they are."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float) or type(value).__name__ in ("float64", "float32"):
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f"a grid or set value must be finite, got {v}")
        return repr(v)
    if hasattr(value, "item"):  # a numpy integer
        return yaml_text(value.item())
    return str(value)


def _grid_texts(grid):
    axes = []
    for name, values in grid.items():
        if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
            values = [values]
        axes.append((str(name), [yaml_text(v) for v in values]))
    return axes


def _points_of(table_json, indices=None):
    points = json.loads(table_json)["points"]
    if indices is not None:
        for point, index in zip(points, indices):
            point["point"] = index
    return points


def _run_chunk(scenario, grid, sets, steps, indices):
    """On a worker: the points `indices` of the grid, each run on its own (a one-point sweep)."""
    names = [g[0] for g in grid]
    sizes = [len(g[2]) for g in grid]
    out = []
    for index in indices:
        rest, chosen = index, [None] * len(grid)
        for g in reversed(range(len(grid))):  # the first axis varies slowest, as in kbc sweep
            chosen[g] = grid[g][2][rest % sizes[g]]
            rest //= sizes[g]
        one = [(names[g], grid[g][1], [chosen[g]]) for g in range(len(grid))]
        out.extend(_points_of(_kbc._sweep_json(scenario, one, sets, steps, 1), [index]))
    return out


def sweep(scenario, grid, client=None, set=None, steps=None, jobs=None, chunk=None):
    """Runs the scenario over the cartesian product of `grid` ({name or KEY.PATH: values}, the first
    varying slowest), as `kbc sweep SCENARIO --grid NAME=v1,v2,... --set ... --steps N` does, and
    returns its JSON points: one dict per point, in grid order, with the fields of `kbc sweep --format
    json`'s points (point, settings, status, ms_baseline, ms_kbc, improvement, ms_kbc_after_warmup,
    axes, iterations_per_step, timeouts, bound_hits, passthrough_samples, firing_cap_samples,
    fault_samples; diagnostics for a point that did not run).

    client=None: the points run on `jobs` local threads (default: all cores), the GIL released.
    client=a dask.distributed.Client: they run on its workers, `chunk` points per task (default: about
    four tasks per worker); every worker must see the same scenario files at the same paths and have
    the same kbc build on its PYTHONPATH. Any scenario key can be a grid axis, e.g. plant.noise.seed
    for Monte Carlo runs. Raises kbc.LoadError (every FILE:LINE:COL line) for a scenario or a value that
    cannot load, before anything runs."""
    scenario = os.path.abspath(str(scenario))
    sets = [(str(p), yaml_text(v)) for p, v in (set or {}).items()]
    n = 0 if steps is None else int(steps)
    if steps is not None and n < 1:
        raise ValueError(f"steps must be at least 1, got {steps}")
    if not grid:
        raise ValueError("sweep: the grid needs at least one axis")
    resolved = [tuple(g) for g in _kbc._prepare_grid(scenario, _grid_texts(grid), sets, n)]
    total = 1
    for g in resolved:
        total *= len(g[2])
    if client is None:
        threads = int(jobs) if jobs else (os.cpu_count() or 1)
        return _points_of(_kbc._sweep_json(scenario, resolved, sets, n, max(1, min(threads, total))))
    if chunk is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        chunk = max(1, math.ceil(total / (4 * workers)))
    chunks = [list(range(i, min(i + chunk, total))) for i in range(0, total, chunk)]
    futures = client.map(_run_chunk, [scenario] * len(chunks), [resolved] * len(chunks), [sets] * len(chunks),
                         [n] * len(chunks), chunks, pure=False)
    points = []
    for part in client.gather(futures):
        points.extend(part)
    return points
