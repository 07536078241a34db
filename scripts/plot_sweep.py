#!/usr/bin/python3
"""Figures of `wbmppi sweep` results (called by `wbmppi plot`).

One panel per results.csv. An interpolation sweep gives paper Fig. 5 style bars (mean +- std of the
closed-loop cost per interpolation, grouped by task, each bar labelled with its successes); a sweep
of `variants` alone (e.g. sweeps/planners.yaml) gives the same bars per variant; any other sweep gives a Fig. 6 style curve
(mean +- std against the swept parameter, one line per plant engine, the base config's value as a
dashed line, read from sweep.json beside the CSV). Falls are shown: each bar is labelled with the
runs that fell, and curve points where a run fell are ringed in red with the count beside them (a
fallen run is charged its fallen state's cost for every stage it did not run, so it never scores
below a run that stayed up). Prints the numbers it plots.
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIXED = {"task", "seed", "plant", "cost", "success", "fell", "planning_ms_mean", "time_to_goal_s"}
INTERPOLATION_ORDER = ["direct", "zero", "linear", "cubic"]
LOG_X = {"planner.lambda", "planner.samples"}


def fail(msg):
    print(f"plot: {msg}", file=sys.stderr)
    sys.exit(2)


def load(path):
    if not os.path.isfile(path):
        fail(f"'{path}' not found")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"'{path}' has no rows")
    keys = [k for k in rows[0].keys() if k not in FIXED]
    if not keys:
        fail(f"'{path}': no swept key column (expected a results.csv of wbmppi sweep)")
    meta = {}
    side = os.path.join(os.path.dirname(os.path.abspath(path)), "sweep.json")
    if os.path.isfile(side):
        with open(side) as f:
            meta = json.load(f)
    return rows, keys, meta


def stats(values):
    mean = statistics.fmean(values)
    std = statistics.stdev(values) if len(values) > 1 else 0.0
    return mean, std


def group(rows, *cols):
    out = {}
    for r in rows:
        out.setdefault(tuple(r[c] for c in cols), []).append(r)
    return out


def bars(ax, rows, key, path, order, title):
    tasks = []
    for r in rows:
        r.setdefault("task", "task")
        if r["task"] not in tasks:
            tasks.append(r["task"])
    if key == "planner.interpolation":
        tasks.sort(key=lambda t: (t != "trot", t))
    present = [v for v in order if any(r[key] == v for r in rows)]
    width = 0.8 / max(1, len(present))
    print(f"# {path}: closed-loop cost, mean +- std (n), success rate, falls")
    for i, interp in enumerate(present):
        means, stds, falls = [], [], []
        for t in tasks:
            sel = [r for r in rows if r["task"] == t and r[key] == interp]
            m, s = stats([float(r["cost"]) for r in sel]) if sel else (math.nan, 0)
            ok = sum(int(r["success"]) for r in sel)
            fell = sum(int(r["fell"]) for r in sel)
            ttg = [float(r["time_to_goal_s"]) for r in sel if r.get("time_to_goal_s")]
            med = f"{statistics.median(ttg):.2f} s" if ttg else "-"
            print(f"{t:>8} {interp:>7}: {m:10.1f} +- {s:8.1f} ({len(sel)})  success {ok}/{len(sel)}"
                  f"  fell {fell}/{len(sel)}  median time to goal {med}")
            means.append(m)
            stds.append(s)
            falls.append((fell, len(sel)))
        xs = [j + (i - (len(present) - 1) / 2) * width for j in range(len(tasks))]
        ax.bar(xs, means, width, yerr=stds, capsize=3, label=interp)
        for x, m, (fell, n), t in zip(xs, means, falls, tasks):
            ok = sum(int(r["success"]) for r in rows if r["task"] == t and r[key] == interp)
            label = f"{ok}/{n} ok" + (f", {fell} fell" if fell else "")
            ax.annotate(label, (x, m), ha="center", va="bottom", fontsize=7,
                        color="red" if fell else "black", rotation=90)
    ax.set_xticks(range(len(tasks)))
    ax.set_xticklabels(tasks)
    ax.set_ylabel("closed-loop cost")
    ax.set_title(title)
    ax.legend()


def transfer(ax, rows, meta, path):
    """Levels (e.g. plant perturbations) x variants (e.g. planners): successes per task."""
    levels = list(meta.get("levels", {})) or sorted({r["level"] for r in rows})
    variants = list(meta.get("variants", {})) or sorted({r["variant"] for r in rows})
    tasks = []
    for r in rows:
        r.setdefault("task", "task")
        if r["task"] not in tasks:
            tasks.append(r["task"])
    print(f"# {path}: successes / trials, median time to goal [s], median closed-loop cost")
    print("| task | level | " + " | ".join(variants) + " |")
    print("|---|---|" + "---|" * len(variants))
    totals = {v: [] for v in variants}
    for t in tasks:
        for lv in levels:
            cells = []
            for v in variants:
                sel = [r for r in rows if r["task"] == t and r["level"] == lv and r["variant"] == v]
                ok = sum(int(r["success"]) for r in sel)
                ttg = [float(r["time_to_goal_s"]) for r in sel if r.get("time_to_goal_s")]
                cost = [float(r["cost"]) for r in sel]
                med_t = f"{statistics.median(ttg):.2f}" if ttg else "-"
                med_c = f"{statistics.median(cost):.3g}" if cost else "-"
                cells.append(f"{ok}/{len(sel)}, {med_t}, {med_c}")
            print(f"| {t} | {lv} | " + " | ".join(cells) + " |")
    width = 0.8 / max(1, len(variants))
    for i, v in enumerate(variants):
        ok, n = [], []
        for lv in levels:
            sel = [r for r in rows if r["level"] == lv and r["variant"] == v]
            ok.append(sum(int(r["success"]) for r in sel))
            n.append(len(sel))
        xs = [j + (i - (len(variants) - 1) / 2) * width for j in range(len(levels))]
        ax.bar(xs, [o / m if m else 0 for o, m in zip(ok, n)], width, label=v)
        for x, o, m in zip(xs, ok, n):
            ax.annotate(f"{o}/{m}", (x, o / m if m else 0), ha="center", va="bottom", fontsize=7,
                        rotation=90)
    ax.set_xticks(range(len(levels)))
    ax.set_xticklabels(levels, rotation=30, ha="right")
    ax.set_ylim(0, 1.25)
    ax.set_ylabel(f"success rate over {', '.join(tasks)}")
    ax.set_title("transfer: plant perturbation x planner")
    ax.legend()


def curve(ax, rows, keys, meta, path):
    key, others = keys[0], keys[1:]  # x axis: the first key; one line per plant and other values
    print(f"# {path}: closed-loop cost against {key}, mean +- std (n), success rate")
    for series, sel in sorted(group(rows, "plant", *others).items()):
        plant = " ".join([series[0]] + [f"{k}={v}" for k, v in zip(others, series[1:])])
        by = group(sel, key)
        xs = sorted(by, key=lambda v: float(v[0]))
        ms, ss, fl = [], [], []
        for x in xs:
            m, s = stats([float(r["cost"]) for r in by[x]])
            ok = sum(int(r["success"]) for r in by[x])
            fell = sum(int(r["fell"]) for r in by[x])
            print(f"{plant:>7} {key}={x[0]:>6}: {m:10.1f} +- {s:8.1f} ({len(by[x])})  success {ok}/{len(by[x])}"
                  f"  fell {fell}/{len(by[x])}")
            ms.append(m)
            ss.append(s)
            fl.append(fell)
        xv = [float(x[0]) for x in xs]
        ax.errorbar(xv, ms, yerr=ss, marker="o", capsize=3, label=plant)
        for x, m, fell in zip(xv, ms, fl):
            if fell:
                ax.scatter([x], [m], s=120, facecolors="none", edgecolors="red", zorder=3)
                ax.annotate(f"{fell} fell", (x, m), fontsize=7, color="red",
                            textcoords="offset points", xytext=(6, 6))
        best = xv[ms.index(min(ms))]
        print(f"{plant:>7} minimum mean cost at {key}={best:g}")
    default = meta.get("defaults", {}).get(key, {})
    if default:
        value = float(next(iter(default.values())))
        ax.axvline(value, linestyle="--", color="gray", label=f"default {value:g}")
    if key in LOG_X:
        ax.set_xscale("log")
    ax.set_xlabel(key)
    ax.set_ylabel("closed-loop cost")
    ax.legend()


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("csv", nargs="+", help="results.csv of wbmppi sweep (one panel each)")
    p.add_argument("--out", required=True, help="PNG to write")
    a = p.parse_args()
    n = len(a.csv)
    cols = 1 if n == 1 else 2
    rows_n = math.ceil(n / cols)
    fig, axes = plt.subplots(rows_n, cols, figsize=(6 * cols, 4.2 * rows_n), squeeze=False)
    for i, path in enumerate(a.csv):
        rows, keys, meta = load(path)
        ax = axes[i // cols][i % cols]
        if keys == ["planner.interpolation"]:
            bars(ax, rows, keys[0], path, INTERPOLATION_ORDER, "interpolation (Fig. 5)")
        elif keys == ["variant", "level"]:
            transfer(ax, rows, meta, path)
        elif keys == ["variant"]:
            order = list(meta.get("variants", {})) or sorted({r["variant"] for r in rows})
            bars(ax, rows, keys[0], path, order, "planners at an equal rollout budget")
        else:
            curve(ax, rows, keys, meta, path)
    for j in range(n, rows_n * cols):
        axes[j // cols][j % cols].axis("off")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
