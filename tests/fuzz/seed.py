#!/usr/bin/env python3
"""(Re)writes the seed part of tests/fuzz/corpus/ from the repository's own inputs.

rules/      rules/paper.yaml, tests/rules/*.yaml, tests/bad/* (rule, YAML and expression cases) and
            tests/bad/support/*.yaml
expression/ every expression of those rule files (conditions, checks, action values) and of
            tests/bad/expr_*, plus a few written here
scenario/   scenarios/*.yaml, tests/bad/scenario_*.yaml, tests/bad/csv/scenario_*.yaml, and two
            with `#override PATH=VALUE` lines
learned_csv/ tests/bad/learned/learned_*.yaml, tests/bad/csv/*.csv, and a few valid learned files and
            CSV tables written here

Seed files are named seed-*; the fuzzer's findings are committed as finding-* and never touched here.
Run from anywhere: python3 tests/fuzz/seed.py (needs PyYAML only for the expressions).
"""
import glob
import hashlib
import os
import re

root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
corpus = os.path.join(root, "tests", "fuzz", "corpus")


def put(target, name, data):
    name = re.sub(r"[^A-Za-z0-9_.-]", "_", name)
    with open(os.path.join(corpus, target, "seed-" + name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def read(path):
    with open(path, "rb") as f:
        return f.read()


def rel(path):
    return os.path.relpath(path, root).replace("/", "_")


for target in ("rules", "expression", "scenario", "learned_csv"):
    os.makedirs(os.path.join(corpus, target), exist_ok=True)
    for old in glob.glob(os.path.join(corpus, target, "seed-*")):
        os.remove(old)

bad = sorted(glob.glob(os.path.join(root, "tests", "bad", "*")))
rule_files = [os.path.join(root, "rules", "paper.yaml")] + sorted(glob.glob(os.path.join(root, "tests", "rules", "*.yaml")))
rule_files += [p for p in bad if os.path.isfile(p) and not os.path.basename(p).startswith("scenario_")
               and not p.endswith((".sh", "EXPECTATIONS", "CMakeLists.txt"))]
rule_files += sorted(glob.glob(os.path.join(root, "tests", "bad", "support", "*.yaml")))
for p in rule_files:
    put("rules", rel(p), read(p))

scenario_files = sorted(glob.glob(os.path.join(root, "scenarios", "*.yaml")))
scenario_files += [p for p in bad if os.path.basename(p).startswith("scenario_")]
scenario_files += sorted(glob.glob(os.path.join(root, "tests", "bad", "csv", "scenario_*.yaml")))
for p in scenario_files:
    put("scenario", rel(p), read(p))
sine = read(os.path.join(root, "scenarios", "paper_linear_sine.yaml"))
put("scenario", "overrides_sine", b"#override steps=20\n#override controller.parameters.K=0.5\n" + sine)
put("scenario", "overrides_bad_paths", b"#override a.b.c=1\n#override steps.x=[1, 2]\n#override plant={}\n" + sine)
put("scenario", "overrides_on_a_list", b"#override a.b=1\n- 1\n- 2\n")

for p in sorted(glob.glob(os.path.join(root, "tests", "bad", "learned", "learned_*.yaml"))):
    put("learned_csv", rel(p), read(p))
for p in sorted(glob.glob(os.path.join(root, "tests", "bad", "csv", "*.csv"))):
    put("learned_csv", rel(p), read(p))
slots = "slots: [axis, k, count, last_c, last_dc, err_hold, err_trend]\n"
put("learned_csv", "learned_one_axis", "kbc_learned: 1\nrule_base: paper\nparameters:\n  K: 0.45\ntemplate: experience\n" +
    slots + "facts:\n  - [0, 299, 298, 1.5, 0.125, 0.04, 0.0001]\n")
put("learned_csv", "learned_two_axes", "kbc_learned: 1\nrule_base: paper\nparameters: {a0: -2, b0: 2}\n"
    "template: experience\n" + slots + "facts:\n  - [1, 19, 18, -0.5, 0, 0, 0]\n  - [0, 19, 18, 0.5, 0, 0, 0]\n")
put("learned_csv", "learned_nothing", "kbc_learned: 1\nparameters: {}\nfacts: []\n")
put("learned_csv", "csv_y", "k,t,y\n" + "".join("%d,%d,%g\n" % (k, k, 0.5 * k) for k in range(30)))
put("learned_csv", "csv_q2_q1", "\ufeffq2,k,q1\r\n" + "".join("%g,%d,%g\r\n" % (-0.01 * k, k, 0.01 * k) for k in range(30)))
put("learned_csv", "csv_t_q1_q2", "t,q1,q2\n" + "".join("%.2f,%g,%g\n" % (0.01 * k, 0.1, 0.2) for k in range(30)))

expressions = set()
try:
    import yaml

    def walk(node, key=None):
        if isinstance(node, dict):
            for k, v in node.items():
                if key in ("set", "assert") or (isinstance(key, str) and "." in key):
                    walk(v, "value")
                walk(v, k)
        elif isinstance(node, list):
            for v in node:
                walk(v, key)
        elif isinstance(node, (str, int, float)) and key in ("if", "check", "call", "value", "set"):
            expressions.add(str(node))

    for p in rule_files:
        try:
            for doc in yaml.safe_load_all(read(p)):
                walk(doc)
        except Exception:
            pass
except ImportError:
    print("seed.py: no PyYAML; only the written expressions are seeded")
expressions.update([
    "a0 < b0", "K_low <= K && K <= K_high", "n.c - n.target", "n.e > eps ? n.a : n.b",
    "!(s.k == n.k) || not n.done and n.iter >= N", "clamp(x.last_c + (x.err_trend < x.err_hold ? x.last_dc : 0), a0, b0)",
    "min(1, 2, 3, 4, 5, 6, 7, 8)", "max(n.a, n.b) ^ -2 ^ 0.5", "predict(n.axis, n.c) - n.target",
    "ask_operator(n.axis, -1, a0) * now()", "sqrt(-1) != sqrt(-1)", "e.e == e.e", "1e308 * 10", "5 % 0 + 1 / 0",
    "((((((((((1))))))))))", "-+-+!1", "sign(n.e) * abs(n.e) + floor(1.5) + ceil(-1.5) + log(0) + exp(1000) + pow(2, 10)",
    "true ? false ? 1 : 2 : 3", ".5 + 5. + 1.e3 + 1e-3", "n.c = 1", "a & b", "x.", "s.k.k", "1.2.3", "",
])
for e in sorted(expressions):  # named by content, so that a new expression renames no other
    put("expression", hashlib.sha1(e.encode()).hexdigest()[:12], e)
for p in bad:
    if os.path.basename(p).startswith("expr_"):
        put("expression", "file_" + rel(p), read(p))  # a whole rule file is an expression with many errors
print("seeds: rules %d, expression %d, scenario %d, learned_csv %d" % tuple(
    len(glob.glob(os.path.join(corpus, t, "seed-*"))) for t in ("rules", "expression", "scenario", "learned_csv")))
