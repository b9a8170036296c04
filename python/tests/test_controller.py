# A control loop written in Python around its own plant, stepping kbc.Controller: the same figures as
# the same loop in C++ (reference_loop.cpp); predictors checked at construction; host functions that
# raise become the documented fault; listeners; reload; learned knowledge and explanations.
import math
import os
import subprocess

import numpy as np
import pytest

import kbc

AXES, STEPS = 2, 300


def desired(axis, k):
    t = float(k)
    return 10.0 * math.sin(2 * math.pi * t / 60.0) if axis == 0 else 5.0 * math.cos(2 * math.pi * t / 90.0)


class LagServo:
    """The host's own servo loop: y(k+1) = a y(k) + b kp (r(k) - y(k))."""

    def __init__(self, a, b, kp):
        self.a, self.b, self.kp, self.y = a, b, kp, 0.0

    def step(self, r):
        u = self.kp * (r - self.y)
        self.y = self.a * self.y + self.b * u


def make_controller(rules, ask_operator=lambda axis, side, bound: 2.0 * bound, parameters=None, **kwargs):
    predictor = kbc.SelfTuningPredictor(axes=AXES, horizon=1, output_order=1, input_order=1)
    return kbc.Controller(rules, predictor, axes=AXES, parameters=parameters or {"eps": 0.01},
                          functions={"ask_operator": ask_operator}, **kwargs)


def python_loop(controller, steps=STEPS, on_step=None):
    plants = [LagServo(0.9, 0.1, 2.0), LagServo(0.8, 0.3, 1.0)]
    square_error = [0.0] * AXES
    for k in range(steps + 1):
        y = np.array([p.y for p in plants])
        if k > 0:
            for a in range(AXES):
                square_error[a] += (y[a] - desired(a, k)) * (y[a] - desired(a, k))
        if k == steps:
            break
        xd = np.array([desired(a, k) for a in range(AXES)])
        target = np.array([desired(a, k + 1) for a in range(AXES)])
        xr = controller.step(k, y, xd, target)
        if on_step:
            on_step(k, controller, xr, xd)
        for a in range(AXES):
            plants[a].step(xr[a])
    return [e / steps for e in square_error]


@pytest.fixture
def rules(source_dir):
    return kbc.RuleBase.load(str(source_dir / "rules" / "paper.yaml"))


def test_python_loop_equals_the_cpp_host(rules, source_dir):
    program = os.environ.get("KBC_PYTHON_LOOP")
    if not program:
        pytest.skip("KBC_PYTHON_LOOP (the C++ reference loop) not given")
    out = subprocess.run([program, str(source_dir / "rules" / "paper.yaml")], capture_output=True, text=True,
                         check=True).stdout
    cpp = [float(line.split()[2]) for line in out.splitlines() if line.startswith("ms ")]
    python = python_loop(make_controller(rules))
    print("MS C++ host:", cpp, "Python loop:", python,
          "largest difference:", max(abs(a - b) for a, b in zip(cpp, python)))
    assert python == cpp
    baseline = python_loop(type("Servo", (), {"step": lambda self, k, y, xd, t: xd})())
    assert all(c < b for c, b in zip(python, baseline))  # the rules improved on the servo alone


def test_rule_base_and_parameters(rules, tmp_path):
    assert "timeout" in rules.rules
    assert rules.default_parameters()["K"] == 0.6
    assert rules.parameters["eps"]["range"] == "(0, inf)"
    assert rules.parameter("N")["integer"]
    with pytest.raises(KeyError):
        rules.parameter("nonesuch")
    text = open(rules.source_file).read()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace('K: {default: 0.6,', 'K: {default: 2,').replace('eps: {default: 0.01,', 'eps: {default: -1,'))
    with pytest.raises(kbc.LoadError) as error:
        kbc.RuleBase.load(str(bad))
    lines = [l for l in str(error.value).splitlines() if ": error: " in l]
    assert len(lines) >= 2 and all(l.startswith(str(bad) + ":") for l in lines), str(error.value)
    with pytest.raises(kbc.LoadError, match="nonesuch.yaml"):
        kbc.RuleBase.load(str(tmp_path / "nonesuch.yaml"))


@pytest.mark.parametrize("options,named", [
    ({"horizon": 0}, "horizon"), ({"horizon": 9}, "horizon"), ({"output_order": 50}, "output_order"),
    ({"forgetting": 1.5}, "forgetting"), ({"trust_window": 1.0}, "trust_window"), ({"delay": 3, "horizon": 2}, "delay"),
    ({"model": "spline"}, "model"), ({"iteration": "newton"}, "iteration"), ({"axes": 0}, "axes"),
])
def test_predictor_options_are_checked(options, named):
    with pytest.raises(ValueError, match=named):
        kbc.SelfTuningPredictor(**options)


def test_predictor_takes_every_option_by_keyword():
    p = kbc.SelfTuningPredictor(axes=2, horizon=3, output_order=1, input_order=2, delay=2, forgetting=0.99,
                                initial_covariance=100.0, covariance_limit=500.0, iteration="eq6", model="incremental",
                                warmup=12, trust_ratio=0.8, trust_window=0.9, coupling=True, offset=False,
                                outlier_gate=10.0, outlier_limit=2)
    assert p.horizon == 3 and p.name == "self_tuning"
    assert p.options["model"] == "incremental" and p.options["forgetting"] == 0.99 and p.options["coupling"]
    with pytest.raises(TypeError):
        kbc.SelfTuningPredictor(1)  # keywords only


def test_predictor_takes_the_coupling_by_keyword():
    # coupling: the other axes' references (True, "references") or their output increments ("outputs").
    assert kbc.SelfTuningPredictor(axes=2, coupling="references").options["coupling"] is True
    assert kbc.SelfTuningPredictor(axes=2, coupling="outputs").options["coupling"] == "outputs"
    assert kbc.SelfTuningPredictor(axes=2).options["coupling"] is False
    for bad in ("output", 3, None):
        with pytest.raises(ValueError, match="coupling"):
            kbc.SelfTuningPredictor(axes=2, coupling=bad)
    with pytest.raises(ValueError, match="output_order"):  # 2 + 2 + 2 x 2 other axes + 1 > 8 parameters
        kbc.SelfTuningPredictor(axes=3, coupling="outputs", offset=True)


def test_predictor_takes_a_prior_model_by_keyword(rules):
    # The loops' closed loops y(k+1) = (a - b kp) y(k) + b kp r(k), one model per axis: trusted from sample 0.
    prior = [[0.9 - 0.1 * 2.0, 0.1 * 2.0], [0.8 - 0.3 * 1.0, 0.3 * 1.0]]
    p = kbc.SelfTuningPredictor(axes=AXES, horizon=1, output_order=1, input_order=1, prior=prior,
                                prior_covariance=0.5)
    assert p.options["prior"] == prior and p.options["prior_covariance"] == 0.5
    assert kbc.SelfTuningPredictor(prior=[0.5, 0.1, 0.2, 0.3]).options["prior"] == [[0.5, 0.1, 0.2, 0.3]]
    assert kbc.SelfTuningPredictor().options["prior"] == []
    for bad in ([0.5, 0.1], [[0.5, 0.1, 0.2, 0.3]] * 3, [0.5, float("nan"), 0.2, 0.3], "nominal", [["a", "b"]], []):
        with pytest.raises(ValueError, match="prior"):
            kbc.SelfTuningPredictor(axes=2, prior=bad)
    for covariance in (0.0, 1e300, float("inf")):  # the scenario's range, (0, 1e12]
        with pytest.raises(ValueError, match="prior_covariance"):
            kbc.SelfTuningPredictor(prior=[0.5, 0.1, 0.2, 0.3], prior_covariance=covariance)
    with pytest.raises(ValueError, match="initial_covariance"):
        kbc.SelfTuningPredictor(initial_covariance=1e300)

    def first_trusted(predictor):
        controller = kbc.Controller(rules, predictor, axes=AXES, parameters={"eps": 0.01},
                                    functions={"ask_operator": lambda axis, side, bound: 2.0 * bound})
        trusted = []
        python_loop(controller, steps=20,
                    on_step=lambda k, ctl, xr, xd: trusted.append(not ctl.report(0)["passed_through"]))
        return trusted.index(True)

    assert first_trusted(p) == 0
    assert first_trusted(kbc.SelfTuningPredictor(axes=AXES, horizon=1, output_order=1, input_order=1)) > 0


def test_host_function_exception_becomes_the_host_function_fault(rules):
    calls = []

    def failing_operator(axis, side, bound):
        calls.append((axis, side, bound))
        raise RuntimeError("operator unavailable")

    controller = make_controller(rules, failing_operator, parameters={"eps": 1e-9, "bound_action": 2, "b0": 0.5,
                                                                      "a0": -0.5})
    faults = []

    def check(k, ctl, xr, xd):
        if ctl.status == "fault":
            faults.append(k)
            assert ctl.report(0)["fault"] == "host_function"
            assert np.array_equal(xr, xd)  # every axis passed Xd through
    python_loop(controller, steps=120, on_step=check)
    assert calls and faults, "the rules never asked the operator"
    assert "operator unavailable" in controller.host_error
    assert controller.host_errors == len(calls)


def test_host_function_returning_garbage_is_a_fault_too(rules):
    controller = make_controller(rules, lambda axis, side, bound: "lots",
                                 parameters={"eps": 1e-9, "bound_action": 2, "b0": 0.5, "a0": -0.5})
    statuses = []
    python_loop(controller, steps=120, on_step=lambda k, c, xr, xd: statuses.append(c.status))
    assert "fault" in statuses and controller.host_errors > 0


def test_controller_checks_its_inputs(rules):
    predictor = kbc.SelfTuningPredictor(axes=2)
    with pytest.raises(KeyError, match="nonesuch"):
        kbc.Controller(rules, predictor, axes=2, parameters={"nonesuch": 1}, functions={"ask_operator": max})
    with pytest.raises(kbc.LoadError, match="ask_operator"):
        kbc.Controller(rules, predictor, axes=2)
    with pytest.raises(kbc.LoadError, match="K"):
        kbc.Controller(rules, predictor, axes=2, parameters={"K": 3}, functions={"ask_operator": max})
    controller = make_controller(rules)
    with pytest.raises(ValueError, match="outputs"):
        controller.step(0, np.zeros(3), np.zeros(2), np.zeros(2))
    with pytest.raises(IndexError):
        controller.report(2)


def test_listeners_get_firings_and_faults_after_the_step(rules):
    controller = make_controller(rules)
    events = []
    controller.add_listener(events.append, steps=True)
    per_step = []

    def check(k, ctl, xr, xd):
        mine = [e for e in events if e["k"] == k]
        fired = [e["rule"] for e in mine if e["kind"] == "firing"]
        assert fired == ctl.firings and len(fired) == ctl.last_firings
        assert mine[-1] == {"kind": "step", "k": k, "status": ctl.status}
        per_step.append(len(fired))
    python_loop(controller, steps=60, on_step=check)
    assert sum(per_step) > 0 and "new_sample" in {e.get("rule") for e in events}
    controller.remove_listener(events.append)
    count = len(events)
    controller.step(60, np.zeros(2), np.zeros(2), np.zeros(2))
    assert len(events) == count


def test_reload_keeps_the_old_rules_on_a_broken_file(rules, tmp_path):
    controller = make_controller(rules)
    python_loop(controller, steps=20)
    bad = tmp_path / "edited.yaml"
    bad.write_text("rules: [")
    with pytest.raises(kbc.LoadError):
        kbc.RuleBase.load(str(bad))
    broken = kbc.RuleBase.loads(open(rules.source_file).read().replace("ask_operator", "ask_someone"), "edited.yaml")
    with pytest.raises(kbc.LoadError, match="ask_someone"):
        controller.reload(broken)
    controller.reload(kbc.RuleBase.load(rules.source_file))
    xr = controller.step(20, np.zeros(2), np.ones(2), np.ones(2))
    assert xr.shape == (2,)


def test_learned_knowledge_and_explain_of_a_python_loop(source_dir, tmp_path):
    learning = kbc.RuleBase.load(str(source_dir / "rules" / "paper.yaml"))
    controller = make_controller(learning, parameters={"eps": 0.01, "learn_start": 1}, trace=True)
    python_loop(controller, steps=200)
    saved = tmp_path / "loop.learned.yaml"
    controller.save_learned(saved)
    text = saved.read_text()
    assert "kbc_learned: 1" in text and "experience" in text
    fresh = make_controller(learning, parameters={"eps": 0.01, "learn_start": 1}, trace=True)
    fresh.load_learned(saved)
    python_loop(fresh, steps=10)
    explanation = fresh.explain(0)
    assert explanation.startswith("sample k = 9, axis axis 0:") and "firings, in order:" in explanation
    assert "timeout" in fresh.explain(0, why_not="timeout")
    with pytest.raises(KeyError):
        fresh.explain(0, why_not="nonesuch")
    bad = tmp_path / "bad.learned.yaml"
    bad.write_text(text.replace("kbc_learned: 1", "kbc_learned: 7"))
    with pytest.raises(kbc.LoadError, match="bad.learned.yaml"):
        fresh.load_learned(bad)


def test_oracle_predicts_a_plant_kbc_knows(rules):
    plant = kbc.ArxServo(a=[0.45181, 0.47546], b=[-0.04560, -0.00404], kp=-20.9)
    state = plant.make_state()
    controller = kbc.Controller(rules, kbc.OraclePredictor(plant, horizon=1), axes=1,
                                functions={"ask_operator": lambda a, s, b: 2 * b})
    controller.track(state)
    baseline_state, square, square_baseline = plant.make_state(), 0.0, 0.0
    for k in range(200):
        xd, target = 20 * math.sin(2 * math.pi * k / 60), 20 * math.sin(2 * math.pi * (k + 1) / 60)
        xr = controller.step(k, state.measure(), [xd], [target])
        state.step(xr)
        baseline_state.step([xd])
        square += (state.output()[0] - target) ** 2
        square_baseline += (baseline_state.output()[0] - target) ** 2
    assert square < square_baseline / 10
    with pytest.raises(ValueError, match="OraclePredictor"):
        make_controller(rules).track(state)
