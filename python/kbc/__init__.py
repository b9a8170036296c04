"""kbc from Python: knowledge-based supervisory control (docs/python.md).

    import kbc
    result = kbc.run("scenarios/paper_linear_sine.yaml", set={"controller.parameters.K": 0.5})
    result.summary["axes"][0]["ms_kbc"], result.trace["output"]

    rules = kbc.RuleBase.load("rules/paper.yaml")
    ctl = kbc.Controller(rules, kbc.SelfTuningPredictor(horizon=1), axes=1, parameters={"eps": 0.01},
                         functions={"ask_operator": lambda axis, side, bound: 2 * bound})
    xr = ctl.step(k, outputs, desired, target)      # numpy arrays, one value per axis

    points = kbc.sweep("scenarios/paper_linear_sine.yaml", grid={"K": [0.3, 0.5], "eps": [0.01, 0.02]},
                       client=dask_client)          # or client=None: local threads
"""
import json as _json

from ._kbc import (Controller, LoadError, OraclePredictor, Plant, PlantState, Predictor, RuleBase,
                   SelfTuningPredictor, ArxServo)
from . import _kbc
from ._sweep import sweep, yaml_text

__all__ = ["run", "sweep", "RunResult", "RuleBase", "LoadError", "Controller", "Predictor", "SelfTuningPredictor",
           "OraclePredictor", "Plant", "PlantState", "ArxServo", "save_learned", "load_learned", "explain"]


class RunResult:
    """What kbc.run returns: .summary (summary.json as a dict), .trace (trace.csv, a numpy array per
    column; an empty field is NaN), .warnings (kbc run's `kbc: warning:` lines), .diagnostics (the
    loader's warnings), .explanation (with explain=)."""

    def __init__(self, summary_json, trace, warnings, diagnostics, explanation):
        self.summary_json = summary_json
        self.summary = _json.loads(summary_json)
        self.trace = trace
        self.warnings = list(warnings)
        self.diagnostics = diagnostics
        self.explanation = explanation

    def __repr__(self):
        axes = ", ".join(f"{a['name']}: MS {a['ms_kbc']:.6g} (baseline {a['ms_baseline']:.6g})"
                         for a in self.summary.get("axes", []))
        return f"<kbc.RunResult {self.summary.get('scenario', '')}: {axes}>"


def _sets(values):
    return [(str(path), yaml_text(value)) for path, value in (values or {}).items()]


def run(scenario, set=None, steps=None, *, save_learned=None, load_learned=None, explain=None, checkpoint=None,
        checkpoint_every=None, resume=None):
    """Runs a scenario as `kbc run SCENARIO --set PATH=VALUE ... --steps N` does; the GIL is released
    while it runs. `explain=(k, axis)` or `(k, axis, rule)` also explains sample k (kbc explain; the run
    then stops after it), `save_learned=`/`load_learned=` are kbc run's --save-learned/--load-learned,
    `checkpoint=PATH, checkpoint_every=N` and `resume=PATH` its --checkpoint/--checkpoint-every/--resume
    (the same files: a run resumed here or there gives the same summary and trace, bit for bit).
    Raises kbc.LoadError with every FILE:LINE:COL: error: line when the scenario or the checkpoint to
    resume cannot be used, OSError when a checkpoint cannot be written."""
    step, axis, why_not = -1, 0, ""
    if explain is not None:
        step, axis = int(explain[0]), int(explain[1])
        why_not = str(explain[2]) if len(explain) > 2 and explain[2] else ""
        if step < 0:
            raise ValueError("explain: the sample k must be 0 or more")
    n = 0 if steps is None else int(steps)
    if steps is not None and n < 1:
        raise ValueError(f"steps must be at least 1, got {steps}")
    if (checkpoint is None) != (checkpoint_every is None):
        raise ValueError("checkpoint= and checkpoint_every= go together")
    every = 0 if checkpoint_every is None else int(checkpoint_every)
    if checkpoint is not None and every < 1:
        raise ValueError(f"checkpoint_every must be at least 1, got {checkpoint_every}")
    if explain is not None and (checkpoint is not None or resume is not None):
        raise ValueError("explain= does not go with checkpoint= or resume=")
    return RunResult(*_kbc._run(str(scenario), _sets(set), n, str(save_learned or ""), str(load_learned or ""),
                                step, axis, why_not, str(checkpoint or ""), every, str(resume or "")))


def save_learned(controller, path):
    """Writes what the controller's rules learned (the file kbc run --save-learned writes)."""
    _kbc._save_learned(controller, str(path))


def load_learned(controller, path):
    """Applies a learned file to a controller (checked against its rule base: kbc.LoadError if it does not fit)."""
    _kbc._load_learned(controller, str(path))


def explain(controller, axis=0, why_not=None):
    """The explanation of the controller's last step on one axis (kbc explain), or with why_not=RULE why
    that rule did not fire. The controller needs trace=True."""
    return _kbc._explain(controller, int(axis), str(why_not or ""))


Controller.save_learned = save_learned
Controller.load_learned = load_learned
Controller.explain = explain
