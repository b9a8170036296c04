# kbc.run against the CLI: the same summary.json and trace.csv, bit for bit; errors as kbc.LoadError.
import csv
import math

import numpy as np
import pytest

import kbc
from conftest import cli, cli_json

CASES = [
    ("paper_linear_sine.yaml", {"controller.parameters.K": 0.5}, 400),
    ("paper_linear_noise.yaml", {"plant.noise.seed": 11}, 500),
    ("paper_robot_inaccurate_sine.yaml", {}, 150),
]


def cli_args(path, sets, steps):
    args = ["run", path]
    for key, value in sets.items():
        args += ["--set", f"{key}={kbc.yaml_text(value)}"]
    return args + ["--steps", steps]


def floats(a):  # every float in a JSON document, in order
    if isinstance(a, dict):
        return [x for v in a.values() for x in floats(v)]
    if isinstance(a, list):
        return [x for v in a for x in floats(v)]
    return [a] if isinstance(a, float) else []


@pytest.mark.parametrize("name,sets,steps", CASES)
def test_run_equals_the_cli(scenario, tmp_path, name, sets, steps):
    result = kbc.run(scenario(name), set=sets, steps=steps)
    expected = cli_json(*cli_args(scenario(name), sets, steps))
    assert result.summary == expected  # JSON numbers of 17 digits: equal means the same doubles
    worst = max((abs(a - b) for a, b in zip(floats(result.summary), floats(expected))), default=0.0)
    print(f"{name}: largest difference kbc.run vs kbc run over {len(floats(expected))} numbers: {worst}")
    ms = [a["ms_kbc"] for a in result.summary["axes"]]
    assert all(math.isfinite(m) and m > 0 for m in ms)

    cli(*cli_args(scenario(name), sets, steps), "--out", tmp_path)
    with open(tmp_path / "trace.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert set(result.trace) == set(rows[0])
    for column, values in result.trace.items():
        assert len(values) == len(rows)
        if column in ("axis", "fault"):
            assert list(values) == [r[column] for r in rows]
        else:
            file_values = np.array([float(r[column]) if r[column] else np.nan for r in rows])
            assert np.array_equal(values, file_values, equal_nan=True), column


def test_run_options_reach_the_scenario(scenario):
    short = kbc.run(scenario("paper_linear_sine.yaml"), steps=50)
    assert short.summary["steps"] == 50
    assert len(short.trace["k"]) == 51  # k = 0 .. 50, one axis
    other = kbc.run(scenario("paper_linear_sine.yaml"), set={"controller.parameters.K": 0.3}, steps=50)
    assert other.summary["axes"][0]["ms_kbc"] != short.summary["axes"][0]["ms_kbc"]


def test_bad_scenario_raises_load_error_with_every_line(tmp_path, scenario):
    with pytest.raises(kbc.LoadError) as error:
        kbc.run(scenario("paper_linear_sine.yaml"), set={"controller.parameters.K": 5, "controller.parameters.eps": -1})
    lines = [l for l in str(error.value).splitlines() if ": error: " in l]
    assert len(lines) >= 2, str(error.value)
    assert any("K" in l for l in lines) and any("eps" in l for l in lines)
    assert isinstance(error.value, ValueError)
    with pytest.raises(kbc.LoadError, match="missing.yaml"):
        kbc.run(tmp_path / "missing.yaml")
    with pytest.raises(ValueError):
        kbc.run(scenario("paper_linear_sine.yaml"), steps=0)


def test_learned_knowledge_and_explain_through_run(scenario, tmp_path):
    learned = tmp_path / "sine.learned.yaml"
    first = kbc.run(scenario("paper_linear_sine_learned.yaml"), steps=300, save_learned=learned)
    assert learned.read_text().startswith("# What the rules")
    again = kbc.run(scenario("paper_linear_sine_learned.yaml"), steps=300, load_learned=learned)
    reference = cli_json("run", scenario("paper_linear_sine_learned.yaml"), "--steps", 300, "--load-learned", learned)
    assert again.summary == reference
    assert first.summary != again.summary

    explained = kbc.run(scenario("paper_linear_sine.yaml"), explain=(120, 0))
    assert explained.explanation == cli("explain", scenario("paper_linear_sine.yaml"), "--step", 120)
    why_not = kbc.run(scenario("paper_linear_sine.yaml"), explain=(120, 0, "timeout"))
    assert why_not.explanation == cli("explain", scenario("paper_linear_sine.yaml"), "--step", 120, "--why-not", "timeout")
    with pytest.raises(kbc.LoadError, match="no rule 'nonesuch'"):
        kbc.run(scenario("paper_linear_sine.yaml"), explain=(120, 0, "nonesuch"))
