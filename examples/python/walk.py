#!/usr/bin/python3
"""Runs the walk config through the Python module, prints the summary and plots the trunk path.

    PYTHONPATH=build/python examples/python/walk.py [configs/walk.yaml] [--out runs/py-walk]
(installed: PYTHONPATH=<prefix>/lib/python3/dist-packages)"""
import argparse
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import wbmppi  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__)
ap.add_argument("config", nargs="?", default="configs/walk.yaml")
ap.add_argument("--out", default="runs/py-walk")
a = ap.parse_args()

summary = wbmppi.run(wbmppi.load_config(a.config), a.out)
print(json.dumps(summary, indent=2))
with open(os.path.join(a.out, "log.csv")) as f:
    rows = list(csv.DictReader(f))
x = [float(r["root_x"]) for r in rows]
y = [float(r["root_y"]) for r in rows]
plt.plot(x, y, label="trunk")
plt.plot([float(rows[-1]["goal_x"])], [float(rows[-1]["goal_y"])], "r*", label="final goal")
plt.axis("equal")
plt.xlabel("x [m]")
plt.ylabel("y [m]")
plt.legend()
png = os.path.join(a.out, "trunk_path.png")
plt.savefig(png, dpi=100)
print(f"wrote {png}")
