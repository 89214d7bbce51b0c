"""The study's outputs: ``results.csv`` (one row per unit × scenario),
``units.csv`` (each unit's drawn parameters), ``timing.csv``, ``report.md``
with the population figures (median, p95, worst) and PNGs (the distribution
of each figure across units; the traces of the worst unit)."""
from __future__ import annotations

import csv
import math
import pathlib

import numpy as np

from study import tolerances as T

#: (column, label, unit, scale): the figures of the population table.
FIGURES = (
    ("y_max", "y error max", "mm", 1e3),
    ("y_mean", "y error mean", "mm", 1e3),
    ("x_f_max", "x_f error max", "mm", 1e3),
    ("F_std", "F_e error std", "N", 1.0),
    ("F_max", "F_e error max", "N", 1.0),
    ("F_p99", "F_e error p99", "N", 1.0),
    ("false_contacts_per_h", "false contacts", "1/h", 1.0),
    ("false_losses_per_h", "false contact losses", "1/h", 1.0),
    ("onset_latency", "contact onset latency", "ms", 1e3),
    ("onset_force_rise", "true force rise during the onset latency", "N", 1.0),
    ("loss_latency", "contact-loss latency", "ms", 1e3),
    ("stiffness_rel", "stiffness error", "%", 100.0),
    ("sensor_faults", "sensor faults", "samples", 1.0),
)


def _columns(rows) -> list:
    cols = []
    for r in rows:
        for k in r:
            if k not in cols:
                cols.append(k)
    return cols


def _cell(v):
    if isinstance(v, float):
        return repr(v)
    return str(v)


def write_csv(path: pathlib.Path, rows: list, columns: list | None = None):
    columns = columns or _columns(rows)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([_cell(r.get(c, "")) for c in columns])


def read_csv(path: pathlib.Path) -> list:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def population(values) -> dict:
    """median, p95 and worst (largest) of one figure across units, nearest
    rank (a missed event, inf, is then a value like any other)."""
    x = np.asarray([v for v in values if v is not None and not (isinstance(v, float) and math.isnan(v))], float)
    if len(x) == 0:
        return {"n": 0, "median": float("nan"), "p95": float("nan"), "worst": float("nan")}
    return {"n": len(x), "median": float(np.percentile(x, 50, method="higher")),
            "p95": float(np.percentile(x, 95, method="higher")), "worst": float(x.max())}


def per_unit(rows: list) -> dict:
    """Each calibrated unit's figures over the whole suite: the worst of
    every scenario, false contacts and false contact losses per hour over
    all the runs together, sensor faults summed."""
    by_unit: dict = {}
    for r in rows:
        if r.get("calibration") != "ok":
            continue
        by_unit.setdefault(r["unit"], []).append(r)
    out = {}
    for u, rs in by_unit.items():
        d = {}
        for col, *_ in FIGURES:
            vals = [float(r[col]) for r in rs if r.get(col) not in (None, "") and not math.isnan(float(r[col]))]
            d[col] = max(vals) if vals else float("nan")
        dur = sum(float(r["duration"]) for r in rs)
        for n in ("false_contacts", "false_losses"):
            d[f"{n}_per_h"] = sum(float(r[n]) for r in rs if r.get(n) not in (None, "")) * 3600.0 / dur
        d["sensor_faults"] = sum(float(r["sensor_faults"]) for r in rs)
        out[u] = d
    return out


def _fmt(x, scale):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    if math.isinf(x):
        return "missed"
    v = x * scale
    return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"


def _settings(cfg) -> list:
    """The report's line on what the study changed from the defaults (none: no line)."""
    parts = []
    # A report made from a bare namespace (the tests', a notebook's) has neither.
    for what, pairs in (("plant parameters set on every unit after its draw (`--set`)",
                         getattr(cfg, "overrides", ())),
                        ("estimator parameters set in every run (`--estimator-set`)",
                         getattr(cfg, "estimator_overrides", ()))):
        if pairs:
            parts.append(what + ": " + ", ".join(f"`{n}` = {v:g}" for n, v in pairs))
    return ["Changed from the defaults: " + "; ".join(parts) + ".", ""] if parts else []


def markdown(res, cfg, nominal: dict, worst: tuple | None, timing: dict) -> str:
    rows = res.rows
    units = per_unit(rows)
    n_units = len(res.units)
    refused = [u for u in res.units if u.calibration != "ok" and not u.calibration.startswith("error: ")]
    failed = [u for u in res.units if u.calibration.startswith("error: ")]
    lines = ["# Tolerance study of a production batch", "",
             f"{n_units} units (study seed {cfg.seed}), each calibrated on the simulated rig with "
             "`mechano calibrate`, baked with `fmu-build --calibration` and scored over whole runs "
             "(no settle windows) against GripperPlant's ground truth. Master: "
             f"{cfg.master}; {res.workers} worker(s); {res.wall:.1f} s wall.", "",
             *_settings(cfg),
             "## Population, over the whole scenario suite", "",
             "Per unit the worst figure of any scenario (false contacts and false contact losses: per hour "
             "over all runs; "
             "sensor faults: summed). Median, 95th percentile (nearest rank) and worst over the "
             "calibrated units.", "",
             "| figure | median | p95 | worst | worst unit |", "|---|---|---|---|---|"]
    for col, label, unit, scale in FIGURES:
        vals = {u: d[col] for u, d in units.items()}
        p = population(vals.values())
        finite = {u: v for u, v in vals.items() if not math.isnan(v)}
        wu = max(finite, key=lambda u: finite[u]) if finite else "—"
        lines.append(f"| {label} [{unit}] | {_fmt(p['median'], scale)} | {_fmt(p['p95'], scale)} | "
                     f"{_fmt(p['worst'], scale)} | {wu} |")
    ok = [r for r in rows if r.get("calibration") == "ok"]
    hours = sum(float(r["duration"]) for r in ok) / 3600.0
    if hours > 0:
        pooled = {n: sum(float(r[n]) for r in ok if r.get(n) not in (None, "")) for n in ("false_contacts", "false_losses")}
        lines += ["", f"Pooled over all {len(ok)} runs of the calibrated units ({hours:.2f} h): "
                  f"{pooled['false_contacts']:.0f} false contacts ({pooled['false_contacts'] / hours:.3g} per hour), "
                  f"{pooled['false_losses']:.0f} false contact losses ({pooled['false_losses'] / hours:.3g} per hour)."]
    lines += ["", f"Calibrations refused by `mechano calibrate`: {len(refused)} of {n_units}.", ""]
    for u in refused:
        lines.append(f"- unit {u.index}: {u.calibration}")
    if failed:
        lines += ["", f"Units whose run failed (a tool or FMU error, not a finding): {len(failed)}.", ""]
        lines += [f"- unit {u.index}: {u.calibration}" for u in failed]
    drivers = _drivers(res, units)
    if drivers:
        lines += ["", "## What drives each figure", "",
                  f"Pearson correlation across the {len(units)} calibrated units between each figure and "
                  "each drawn parameter; the two strongest. A hint where to look, not a proof "
                  "(few units give loose correlations).", "",
                  "| figure | parameter (r) |", "|---|---|"]
        lines += [f"| {label} | {d} |" for label, d in drivers]
    lines += ["", "## By scenario", "", "Median / p95 / worst over units.", "",
              "| scenario | " + " | ".join(f"{l} [{un}]" for _, l, un, _ in FIGURES[:6]) + " |",
              "|---" * 7 + "|"]
    for scen in dict.fromkeys(r["scenario"] for r in rows):
        cells = []
        for col, _, _, scale in FIGURES[:6]:
            p = population(float(r[col]) for r in rows if r["scenario"] == scen and r.get("calibration") == "ok")
            cells.append(f"{_fmt(p['median'], scale)} / {_fmt(p['p95'], scale)} / {_fmt(p['worst'], scale)}")
        lines.append(f"| {scen} | " + " | ".join(cells) + " |")
    lines += ["", "The contact flags by scenario: false events per run (median / p95 / worst over units) and "
              "their sum over all units.", "",
              "| scenario | false contacts per run | all units | false contact losses per run | all units |",
              "|---|---|---|---|---|"]
    for scen in dict.fromkeys(r["scenario"] for r in rows):
        cells = []
        for col in ("false_contacts", "false_losses"):
            xs = [float(r[col]) for r in rows if r["scenario"] == scen and r.get("calibration") == "ok"
                  and r.get(col) not in (None, "")]
            p = population(xs)
            cells.append(f"{_fmt(p['median'], 1.0)} / {_fmt(p['p95'], 1.0)} / {_fmt(p['worst'], 1.0)} | "
                         f"{_fmt(float(sum(xs)), 1.0) if xs else '—'}")
        lines.append(f"| {scen} | " + " | ".join(cells) + " |")
    if worst:
        idx, params, why = worst
        lines += ["", f"## The worst unit: {idx}", "", why, "",
                  "Its traces: `worst_unit_<scenario>.png`.", "", "| parameter | nominal | this unit | in its band |",
                  "|---|---|---|---|"]
        for tol in T.TOLERANCES:
            v = params[tol.name]
            c = nominal[tol.name] if tol.centre is None else tol.centre
            if tol.relative:
                f = tol.fixed(nominal) if tol.fixed else 0.0
                u = ((v - f) / (nominal[tol.name] - f) - 1.0) / tol.spread
            else:
                u = (v - c) / tol.spread
            lines.append(f"| `{tol.name}` | {nominal[tol.name]:.6g} | {v:.6g} | {u:+.2f} |")
    lines += ["", "## Tolerances", "", T.table_markdown(), "", "## Throughput", ""]
    for k, v in timing.items():
        lines.append(f"- {k}: {v}")
    return "\n".join(lines) + "\n"


def _drivers(res, units: dict) -> list:
    if len(units) < 5:
        return []
    params = {u.index: u.params for u in res.units}
    order = sorted(units)
    out = []
    for col, label, unit, _ in FIGURES:
        y = np.array([units[u][col] for u in order], float)
        if not np.all(np.isfinite(y)) or np.ptp(y) == 0:
            continue
        rs = []
        for tol in T.TOLERANCES:
            x = np.array([params[u][tol.name] for u in order], float)
            if np.ptp(x) > 0:
                rs.append((abs(float(np.corrcoef(x, y)[0, 1])), float(np.corrcoef(x, y)[0, 1]), tol.name))
        rs.sort(reverse=True)
        out.append((f"{label} [{unit}]", ", ".join(f"`{n}` ({r:+.2f})" for _, r, n in rs[:2])))
    return out


def figure_pngs(rows: list, out: pathlib.Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.get("calibration") == "ok"]
    scen = list(dict.fromkeys(r["scenario"] for r in ok))
    for col, label, unit, scale in FIGURES:
        data = []
        for s in scen:
            x = np.array([float(r[col]) for r in ok if r["scenario"] == s], float) * scale
            data.append(x[np.isfinite(x)])
        if not any(len(d) for d in data):
            continue
        fig, ax = plt.subplots(figsize=(9, 4.5), constrained_layout=True)
        for i, d in enumerate(data):
            jitter = np.linspace(-0.15, 0.15, len(d)) if len(d) > 1 else np.zeros(len(d))
            ax.plot(np.full(len(d), i) + jitter, d, "o", ms=3, alpha=0.6, color="tab:blue")
            if len(d):
                ax.plot([i - 0.3, i + 0.3], [np.median(d)] * 2, color="k")
        ax.set_xticks(range(len(scen)), scen, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(f"{label} [{unit}]")
        ax.set_title(f"{label} across {len({r['unit'] for r in ok})} units (one dot per unit, line: median)")
        ax.grid(alpha=0.3)
        fig.savefig(out / f"distribution_{col}.png", dpi=100)
        plt.close(fig)
