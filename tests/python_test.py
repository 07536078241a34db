#!/usr/bin/python3
"""The Python module against the C++ behaviour it wraps (run by ctest with PYTHONPATH=build/python).

python_test.py SOURCE_DIR"""
import os
import sys
import tempfile

import numpy as np
import wbmppi

SRC = sys.argv[1]
WALK = os.path.join(SRC, "configs", "walk.yaml")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


# Config errors: the C++ message, as wbmppi.ConfigError (a ValueError).
try:
    wbmppi.load_config(WALK, ["planner.samples=0"])
    check(False, "bad override raises")
except wbmppi.ConfigError as e:
    check(isinstance(e, ValueError) and "planner.samples" in str(e) and "[1, 100000]" in str(e),
          f"bad override raises ConfigError naming field and range: {e}")
try:
    wbmppi.load_config(os.path.join(SRC, "configs", "absent.yaml"))
    check(False, "missing file raises")
except (wbmppi.ConfigError, wbmppi.IoError) as e:
    check("absent.yaml" in str(e), f"missing file raises naming it: {e}")

# The planner: shapes, determinism across thread counts, live lambda.
plans = []
for threads in (1, 2):
    p = wbmppi.Planner(wbmppi.load_config(WALK, [f"planner.threads={threads}"]))
    q, v, t = p.initial_state()
    check(q.shape == (p.nq,) and v.shape == (p.nv,), "initial_state shapes")
    for i in range(3):
        plan = p.iterate(q, v, t + 0.01 * i)
    plans.append(plan.knots)
    u = plan.evaluate(t + 0.05)
    check(u.shape == (p.nu,) and np.all(np.isfinite(u)), "plan.evaluate gives nu finite controls")
    check(plan.knots.shape == (4, p.nu), "knots are (K, nu)")
    check(p.rollouts_per_iteration == 30, "30 rollouts per iteration")
check(np.array_equal(plans[0], plans[1]), "same plan for 1 and 2 threads (bitwise)")
p.lambda_ = 0.05
check(p.lambda_ == 0.05, "live lambda")
try:
    p.lambda_ = -1.0
    check(False, "negative lambda raises")
except wbmppi.ConfigError:
    check(p.lambda_ == 0.05, "negative lambda raises and changes nothing")
try:
    p.iterate(np.zeros(3), v, t)
    check(False, "wrong qpos size raises")
except wbmppi.ConfigError as e:
    check("qpos" in str(e), f"wrong qpos size raises: {e}")

# run and evaluate: the same summary as the command writes; seeds seed0.. in evaluate.
with tempfile.TemporaryDirectory() as out:
    cfg = wbmppi.load_config(WALK, ["run.duration_s=0.5", "planner.threads=1"])
    s = wbmppi.run(cfg, out)
    check(s["iterations"] == 50 and s["mode"] == "synchronous", "run returns the summary dict")
    check(all(os.path.isfile(os.path.join(out, f)) for f in ("config.yaml", "log.csv", "summary.json")),
          "run writes config.yaml, log.csv, summary.json")
    again = wbmppi.run(cfg)
    check(again["closed_loop_cost"] == s["closed_loop_cost"], "runs are deterministic")
e = wbmppi.evaluate(wbmppi.load_config(WALK, ["run.duration_s=0.3", "planner.threads=1"]), 2)
check(e["trials"] == 2 and [r["seed"] for r in e["per_trial"]] == [1, 2], "evaluate seeds 1, 2")

sys.exit(1 if failures else 0)
