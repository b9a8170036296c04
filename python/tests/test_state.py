# A Python-stepped controller's state: clone() at k = 150 steps on exactly as the original (self-tuning and
# oracle predictors, the linear sine's plant and the noise scenario's), its host functions called by its own
# steps; save_state() at k = 150 loaded into a fresh controller goes on exactly as well; bytes that do not fit
# are refused with kbc.LoadError and the controller left as it was; kbc.run's checkpoints are kbc run's.
import copy
import csv
import gc
import json
import math

import numpy as np
import pytest

import kbc
from conftest import cli, cli_json

STEPS, CUT = 400, 150
SCENARIO_PARAMETERS = {"K": 0.6, "eps": 0.01, "a0": -30, "b0": 30, "N": 60}  # paper_linear_{sine,noise}.yaml
PLANTS = {  # paper_linear_sine.yaml's and paper_linear_noise.yaml's plant under their servo
    "sine": dict(a=[0.45181, 0.47546], b=[-0.04560, -0.00404], kp=-20.9),
    "noise": dict(a=[0.45181, 0.47546], b=[-0.04560, -0.00404], kp=-20.9, noise_std=0.1, noise_seed=7),
}


def desired(k):
    return 20.0 * math.sin(2 * math.pi * k / 60.0)


class Loop:
    """A controller and the plant it controls, stepped sample by sample from Python."""

    def __init__(self, controller, plant_state, k=0):
        self.controller, self.plant, self.k = controller, plant_state, k

    def run_to(self, end):
        references, outputs = [], []
        while self.k < end:
            xr = self.controller.step(self.k, self.plant.measure(), [desired(self.k)], [desired(self.k + 1)])
            self.plant.step(xr)
            references.append(xr[0])
            outputs.append(self.plant.output()[0])
            self.k += 1
        return np.array(references), np.array(outputs)


@pytest.fixture
def rules(source_dir):
    return kbc.RuleBase.load(str(source_dir / "rules" / "paper.yaml"))


def make_loop(rules, plant_name, predictor_name, parameters=None, functions=None):
    plant = kbc.ArxServo(**PLANTS[plant_name])
    predictor = (kbc.OraclePredictor(plant, horizon=1) if predictor_name == "oracle"
                 else kbc.SelfTuningPredictor(horizon=1))
    controller = kbc.Controller(rules, predictor, parameters=parameters or SCENARIO_PARAMETERS,
                                functions=functions or {"ask_operator": lambda axis, side, bound: 2 * bound})
    state = plant.make_state()
    if predictor_name == "oracle":
        controller.track(state)
    return Loop(controller, state)


def twin_of(loop, make_copy):
    """A second loop in loop's state: the controller copied by make_copy, the plant state copied."""
    plant = loop.plant.copy()
    return Loop(make_copy(loop.controller), plant, loop.k)


def track_own(loop, predictor_name):
    if predictor_name == "oracle":
        loop.controller.track(loop.plant)  # the copy reads its own plant state


CASES = [(p, q) for p in ("sine", "noise") for q in ("self_tuning", "oracle")]


@pytest.mark.parametrize("plant_name,predictor_name", CASES)
@pytest.mark.parametrize("how", ["clone", "copy.copy", "copy.deepcopy"])
def test_a_clone_at_150_steps_on_exactly_as_the_original(rules, plant_name, predictor_name, how):
    never_cloned = make_loop(rules, plant_name, predictor_name)
    whole = never_cloned.run_to(STEPS)
    original = make_loop(rules, plant_name, predictor_name)
    head = original.run_to(CUT)
    make_copy = {"clone": lambda c: c.clone(), "copy.copy": copy.copy, "copy.deepcopy": copy.deepcopy}[how]
    twin = twin_of(original, make_copy)
    track_own(twin, predictor_name)
    assert type(twin.controller) is kbc.Controller and twin.controller is not original.controller
    # The twin first, to the end: had it shared any state with the original, the original's rest would differ.
    twin_rest = twin.run_to(STEPS)
    original_rest = original.run_to(STEPS)
    for series in range(2):  # references, outputs
        assert np.array_equal(twin_rest[series], original_rest[series])
        assert np.array_equal(np.concatenate([head[series], original_rest[series]]), whole[series])
    augments = whole[0] - np.array([desired(k) for k in range(STEPS)])
    assert np.count_nonzero(augments[CUT:]) > (STEPS - CUT) // 2  # the rules were at work after the cut
    print(f"{plant_name}/{predictor_name}/{how}: {STEPS - CUT} samples after the clone, references and outputs "
          f"equal; largest |augment| {np.max(np.abs(augments[CUT:])):.6g}")


ASKING = {"eps": 1e-9, "bound_action": 2, "b0": 0.5, "a0": -0.5}  # the rules ask the operator often


def test_the_clone_calls_the_host_functions_itself(rules):
    calls = []

    def ask_operator(axis, side, bound):
        calls.append(bound)
        return bound  # the bound stays where it is: the rules go on asking

    loop = make_loop(rules, "sine", "self_tuning", parameters=ASKING, functions={"ask_operator": ask_operator})
    loop.run_to(CUT)
    before = loop.controller.host_calls
    assert before == len(calls) > 0
    twin = twin_of(loop, lambda c: c.clone())
    assert twin.controller.host_calls == 0  # a clone's counters start at 0
    del calls[:]
    twin.run_to(STEPS)
    twin_calls = len(calls)
    assert twin_calls > 0
    assert twin.controller.host_calls == twin_calls  # the clone's steps called it, and counted it as its own
    assert loop.controller.host_calls == before  # the original was not called
    loop.run_to(STEPS)
    assert loop.controller.host_calls - before == twin_calls  # the same run, the same calls
    assert len(calls) == 2 * twin_calls
    print(f"host calls after k = {CUT}: clone {twin.controller.host_calls}, original "
          f"{loop.controller.host_calls - before}")


@pytest.mark.parametrize("swap", ["load_state", "reload"])
def test_a_host_function_cannot_swap_the_engine_of_the_step_that_calls_it(rules, swap):
    """load_state or reload from inside a host function (a step running) is refused: a host-function fault."""
    holder = {}

    def ask_operator(axis, side, bound):
        controller = holder["loop"].controller
        if swap == "load_state":
            controller.load_state(holder["state"])
        else:
            controller.reload(rules)
        return bound

    loop = make_loop(rules, "sine", "self_tuning", parameters=ASKING, functions={"ask_operator": ask_operator})
    holder["loop"], holder["state"] = loop, loop.controller.save_state()
    loop.run_to(STEPS)  # crashed the interpreter when the running engine was replaced under the step
    assert loop.controller.host_errors > 0
    assert "between two steps" in loop.controller.host_error
    loop.controller.load_state(holder["state"])  # between two steps: accepted
    loop.controller.reload(rules)


def test_a_clone_outlives_its_original_and_keeps_its_own_host_errors(rules):
    def failing(axis, side, bound):
        raise RuntimeError("the operator went home")

    loop = make_loop(rules, "sine", "self_tuning", parameters=ASKING, functions={"ask_operator": failing})
    loop.run_to(CUT)
    errors = loop.controller.host_errors
    assert errors > 0 and "went home" in loop.controller.host_error
    twin = twin_of(loop, lambda c: c.clone())
    original = loop.controller
    del loop, original
    gc.collect()  # the clone's host functions must not reach into the original's object
    statuses = []
    while twin.k < STEPS:
        twin.run_to(twin.k + 1)
        statuses.append(twin.controller.status)
    assert twin.controller.host_errors > 0 and "went home" in twin.controller.host_error
    assert twin.controller.host_errors == twin.controller.host_calls
    assert "fault" in statuses


def test_listeners_are_not_copied(rules):
    loop = make_loop(rules, "sine", "self_tuning")
    events = []
    loop.controller.add_listener(events.append)
    loop.run_to(20)
    twin = twin_of(loop, lambda c: c.clone())
    count = len(events)
    assert count > 0
    twin.run_to(40)
    assert len(events) == count  # the clone delivers to no one
    loop.run_to(40)
    assert len(events) > count


@pytest.mark.parametrize("plant_name,predictor_name", CASES)
def test_a_state_saved_at_150_loads_into_a_fresh_controller_that_steps_on_exactly(rules, plant_name, predictor_name):
    original = make_loop(rules, plant_name, predictor_name)
    original.run_to(CUT)
    unloaded = make_loop(rules, plant_name, predictor_name)  # the same plant at k = 150, a controller never stepped
    unloaded.plant, unloaded.k = original.plant.copy(), CUT
    track_own(unloaded, predictor_name)
    state = original.controller.save_state()
    assert isinstance(state, bytes) and state.startswith(b"kbc controller state 5\n")
    fresh = make_loop(rules, plant_name, predictor_name)
    fresh.plant, fresh.k = original.plant.copy(), CUT  # the plant is the host's: not in the bytes
    track_own(fresh, predictor_name)
    assert fresh.controller.report(0) != original.controller.report(0)
    fresh.controller.load_state(state)
    assert fresh.controller.status == original.controller.status
    assert fresh.controller.report(0) == original.controller.report(0)
    assert fresh.controller.parameters == original.controller.parameters
    fresh_rest = fresh.run_to(STEPS)
    original_rest = original.run_to(STEPS)
    for series in range(2):
        assert np.array_equal(fresh_rest[series], original_rest[series])
    if predictor_name == "self_tuning":  # without the state it goes otherwise (the oracle needs no learning)
        assert not np.array_equal(unloaded.run_to(STEPS)[0], fresh_rest[0])


def test_a_loaded_controller_explains_its_last_step_and_keeps_its_listeners(rules):
    def traced():
        loop = make_loop(rules, "sine", "self_tuning")
        loop.controller = kbc.Controller(rules, kbc.SelfTuningPredictor(horizon=1), parameters=SCENARIO_PARAMETERS,
                                         functions={"ask_operator": max}, trace=True)
        return loop

    original = traced()
    original.run_to(CUT)
    fresh = traced()
    events = []
    fresh.controller.add_listener(events.append, steps=True)
    fresh.controller.load_state(original.controller.save_state())
    assert fresh.controller.explain(0) == original.controller.explain(0)  # the last step's inputs came along
    assert fresh.controller.firings == original.controller.firings
    fresh.plant, fresh.k = original.plant.copy(), CUT
    fresh.run_to(CUT + 10)
    original.run_to(CUT + 10)
    last = [e["rule"] for e in events if e["k"] == CUT + 9 and e["kind"] == "firing"]
    assert last and last == fresh.controller.firings == original.controller.firings  # the listener still hears
    assert events[-1] == {"kind": "step", "k": CUT + 9, "status": original.controller.status}


def fnv1a(data):
    h = 0xcbf29ce484222325
    for byte in data:
        h = ((h ^ byte) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


def with_payload(state, payload):
    """state's header with its payload replaced (its size and hash made to fit)."""
    lines = state.split(b"\n", 5)
    lines[4] = b"payload %d %016x" % (len(payload), fnv1a(payload))
    return b"\n".join(lines[:5]) + b"\n" + payload


def test_state_bytes_that_do_not_fit_are_refused_and_the_controller_is_unchanged(rules, source_dir):
    loop = make_loop(rules, "noise", "self_tuning")
    loop.run_to(100)
    early = loop.controller.save_state()  # a state that fits, from another sample: read in part, it would show
    early_payload = early.split(b"\n", 5)[5]
    loop.run_to(CUT)
    state = loop.controller.save_state()
    edited = kbc.RuleBase.loads(open(rules.source_file).read().replace("abs(n.e) > eps", "abs(n.e) > eps * 1.0"),
                                str(source_dir / "rules" / "paper.yaml"))
    other_rules = kbc.Controller(edited, kbc.SelfTuningPredictor(horizon=1), parameters=SCENARIO_PARAMETERS,
                                 functions={"ask_operator": max})
    other_axes = kbc.Controller(rules, kbc.SelfTuningPredictor(axes=2, horizon=1), axes=2,
                                parameters=SCENARIO_PARAMETERS, functions={"ask_operator": max})
    other_predictor = make_loop(rules, "noise", "oracle").controller
    other_orders = kbc.Controller(rules, kbc.SelfTuningPredictor(horizon=1, output_order=3), parameters=SCENARIO_PARAMETERS,
                                  functions={"ask_operator": max})
    flipped = bytearray(state)
    flipped[-20] ^= 1
    bad = [
        (loop.controller, b"", "not a kbc controller state"),
        (loop.controller, b"\x00garbage\xff" * 50, "not a kbc controller state"),
        (loop.controller, state.replace(b"state 5\n", b"state 7\n", 1), "format version '7'"),
        (loop.controller, state[:-10], "truncated: .* bytes of payload"),
        (loop.controller, state[:60], "truncated|broken"),
        (loop.controller, state + b"x", "1 bytes after its payload"),
        (loop.controller, bytes(flipped), "corrupt"),
        (loop.controller, with_payload(early, early_payload[:-16]), "does not fit this controller: the data ends early"),
        (loop.controller, with_payload(early, early_payload + b"\0" * 8), "data left after"),
        (loop.controller, with_payload(early, b"\xff" * len(early_payload)), "does not fit this controller"),
        (other_rules, state, "another rule base"),
        (other_axes, state, "1 axes; this controller has 2"),
        (other_predictor, state, "predictor 'self_tuning'; this controller's is 'oracle'"),
        (other_orders, state, "does not fit this controller"),
    ]
    witness = twin_of(loop, lambda c: c.clone())  # what the controller would do untouched
    for controller, data, message in bad:
        with pytest.raises(kbc.LoadError, match=message) as error:
            controller.load_state(data)
        assert isinstance(error.value, ValueError)
        assert str(error.value).startswith("load_state: error: ") and "unchanged" in str(error.value)
        print(str(error.value).splitlines()[0][:160])
    rest, witness_rest = loop.run_to(STEPS), witness.run_to(STEPS)
    for series in range(2):
        assert np.array_equal(rest[series], witness_rest[series])
    other_rules.load_state(other_rules.save_state())  # their own state they take


def test_a_reloaded_controller_saves_with_its_new_rule_base(rules, source_dir):
    loop = make_loop(rules, "sine", "self_tuning")
    loop.run_to(50)
    edited = kbc.RuleBase.loads(open(rules.source_file).read().replace("abs(n.e) > eps", "abs(n.e) > eps * 1.0"),
                                str(source_dir / "rules" / "paper.yaml"))
    before = loop.controller.save_state()
    loop.controller.reload(edited)
    with pytest.raises(kbc.LoadError, match="another rule base"):
        loop.controller.load_state(before)
    loop.controller.load_state(loop.controller.save_state())


# kbc.run's checkpoints: the files kbc run writes and reads.
RUNS = [("paper_linear_sine.yaml", {}, 400), ("paper_linear_noise.yaml", {"plant.noise.seed": 11}, 500)]


def cli_run(path, sets, steps, *more):
    args = ["run", path]
    for key, value in sets.items():
        args += ["--set", f"{key}={kbc.yaml_text(value)}"]
    return [*args, "--steps", steps, *more]


def trace_rows(directory):
    with open(directory / "trace.csv", newline="") as f:
        return list(csv.DictReader(f))


def assert_trace_equals(trace, rows):
    assert set(trace) == set(rows[0])
    for column, values in trace.items():
        if column in ("axis", "fault"):
            assert list(values) == [r[column] for r in rows]
        else:
            assert np.array_equal(values, np.array([float(r[column]) if r[column] else np.nan for r in rows]),
                                  equal_nan=True), column


@pytest.mark.parametrize("name,sets,steps", RUNS)
def test_run_checkpoints_are_the_cli_checkpoints(scenario, tmp_path, name, sets, steps):
    path = scenario(name)
    cli(*cli_run(path, sets, steps, "--checkpoint", tmp_path / "cli.ckpt", "--checkpoint-every", CUT))
    whole = kbc.run(path, set=sets, steps=steps, checkpoint=tmp_path / "py.ckpt", checkpoint_every=CUT)
    # The same header (the payload's hash aside: a few padding bytes of the C++ state differ from run to run).
    headers = [(tmp_path / f).read_bytes().split(b"\n")[:5] for f in ("py.ckpt", "cli.ckpt")]
    assert headers[0][:4] == headers[1][:4] and headers[0][4].split()[:2] == headers[1][4].split()[:2]
    assert whole.summary == kbc.run(path, set=sets, steps=steps).summary  # checkpointing changes nothing
    # Each resumed from the other's file: the CLI's resumed run, bit for bit.
    resumed = kbc.run(path, set=sets, steps=steps, resume=tmp_path / "cli.ckpt")
    cli(*cli_run(path, sets, steps, "--resume", tmp_path / "py.ckpt", "--out", tmp_path / "out"))
    expected = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert resumed.summary == expected == whole.summary
    assert (tmp_path / "out" / "summary.json").read_text() == resumed.summary_json + "\n"
    assert_trace_equals(resumed.trace, trace_rows(tmp_path / "out"))
    assert cli_json(*cli_run(path, sets, steps, "--resume", tmp_path / "py.ckpt")) == resumed.summary


def test_run_checkpoint_errors(scenario, tmp_path):
    path = scenario("paper_linear_noise.yaml")
    kbc.run(path, steps=300, checkpoint=tmp_path / "a.ckpt", checkpoint_every=100)
    with pytest.raises(kbc.LoadError, match="another scenario"):
        kbc.run(path, set={"plant.noise.seed": 11}, steps=300, resume=tmp_path / "a.ckpt")
    with pytest.raises(kbc.LoadError, match="another scenario"):
        kbc.run(path, steps=200, resume=tmp_path / "a.ckpt")
    edited = tmp_path / "edited.yaml"
    edited.write_text(open(scenario("../rules/paper.yaml")).read().replace("abs(n.e) > eps", "abs(n.e) > eps * 1.0"))
    other = tmp_path / "other_rules.yaml"
    other.write_text(open(path).read().replace("../rules/paper.yaml", str(edited)))
    with pytest.raises(kbc.LoadError, match="another rule base"):
        kbc.run(other, steps=300, resume=tmp_path / "a.ckpt")
    with pytest.raises(kbc.LoadError, match="missing.ckpt"):
        kbc.run(path, steps=300, resume=tmp_path / "missing.ckpt")
    truncated = tmp_path / "truncated.ckpt"
    truncated.write_bytes((tmp_path / "a.ckpt").read_bytes()[:-5])
    with pytest.raises(kbc.LoadError, match="truncated"):
        kbc.run(path, steps=300, resume=truncated)
    with pytest.raises(OSError, match="no_such_dir"):
        kbc.run(path, steps=300, checkpoint=tmp_path / "no_such_dir" / "a.ckpt", checkpoint_every=100)
    with pytest.raises(ValueError, match="together"):
        kbc.run(path, steps=300, checkpoint=tmp_path / "b.ckpt")
    with pytest.raises(ValueError, match="at least 1"):
        kbc.run(path, steps=300, checkpoint=tmp_path / "b.ckpt", checkpoint_every=0)
