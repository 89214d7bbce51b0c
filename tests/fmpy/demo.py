"""The main job: calibrate the estimator on the simulated rig, co-simulate
every scenario, and write for each one ``<out>/<scenario>.csv`` and a PNG laid
out like the paper's figures (pressures on top, y and x_f in the middle, F_e
at the bottom; ground truth dashed), then ``<out>/report.md`` with the
accuracy table beside the paper's hardware figures.

    python tests/fmpy/demo.py --out target/demo [--only NAME ...]
"""
from __future__ import annotations

import argparse
import pathlib
import shutil
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import metrics as M  # noqa: E402
import suite  # noqa: E402
from cosim import ESTIMATOR_FMU, PLANT_FMU, Result  # noqa: E402

KPA, MM = 1e3, 1e-3


def progress_bar(label: str):
    start = time.monotonic()

    tty = sys.stdout.isatty()

    def show(frac: float):
        if not tty and frac < 1.0:
            return  # a log file gets one line per scenario
        n = int(frac * 30)
        sys.stdout.write(f"\r  {label:<28} [{'#' * n}{'.' * (30 - n)}] {frac * 100:5.1f}%  {time.monotonic() - start:5.1f} s")
        if frac >= 1.0:
            sys.stdout.write("\n")
        sys.stdout.flush()
    return show


def plot(r: Result, title: str, path: pathlib.Path):
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
    t = r.t
    ax[0].plot(t, r["P1"] / KPA, label="P1 (active, sensor)", color="tab:red")
    ax[0].plot(t, r["P2"] / KPA, label="P2 (passive, sensor)", color="tab:blue")
    ax[0].set_ylabel("gauge pressure [kPa]")
    ax[1].plot(t, r["est.y"] / MM, color="tab:green", label="y (estimated)")
    ax[1].plot(t, r["true_y"] / MM, "--", color="tab:green", alpha=0.8, label="y (true)")
    ax1b = ax[1].twinx()
    ax1b.plot(t, r["est.x_f"] / MM, color="tab:purple", label="x_f (estimated)")
    ax1b.plot(t, r["true_x_f"] / MM, "--", color="tab:purple", alpha=0.8, label="x_f (true)")
    ax[1].set_ylabel("y [mm]")
    ax1b.set_ylabel("x_f [mm]")
    ax[2].plot(t, r["est.F_e"], color="tab:orange", label="F_e (estimated)")
    ax[2].plot(t, r["true_F_e"], "--", color="k", alpha=0.7, label="F_e (true)")
    for name, style in (("contact", "tab:olive"), ("contact_lost", "tab:red")):
        flag = r["est." + name].astype(bool)
        if flag.any():
            ax[2].fill_between(t, 0, 1, where=flag, transform=ax[2].get_xaxis_transform(), color=style,
                               alpha=0.12, label=name)
    ax[2].set_ylabel("F_e [N]")
    ax[2].set_xlabel("t [s]")
    h1, l1 = ax[1].get_legend_handles_labels()
    h2, l2 = ax1b.get_legend_handles_labels()
    ax[1].legend(h1 + h2, l1 + l2, loc="upper right", fontsize=8)
    for a in (ax[0], ax[2]):
        a.legend(loc="upper right", fontsize=8)
        a.grid(alpha=0.3)
    ax[1].grid(alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


#: Written by `bash scripts/bench.sh` (scripts/demo.sh runs it before the co-simulation).
BENCH_REPORT = pathlib.Path(__file__).resolve().parents[2] / "target" / "bench" / "report.md"


#: How the benchmark's fmi2DoStep row begins (bench/src/main.rs writes it).
BENCH_ROW = "| `fmi2DoStep` of one 1 ms period (inputs held) |"


def bench_figure(path: pathlib.Path) -> str:
    """The fmi2DoStep row of the benchmark's report, with the run's mode (the
    report it names has the processor and the load), or where to get it when
    there is no report."""
    if not path.is_file():
        return "not measured: run `bash scripts/bench.sh`"
    text = path.read_text()
    row = next((ln for ln in text.splitlines() if ln.startswith(BENCH_ROW)), None)
    mode = next((ln for ln in text.splitlines() if ln.startswith("Mode: ")), "")
    if row is None:
        return f"not in {path.name}: the FMU was not built for the benchmark"
    value = row.split("|")[2].strip()
    kind = mode[len("Mode: "):].split(".")[0] if mode else "unknown mode"
    return f"{value} (`bash scripts/bench.sh`, {kind}; load and machine: target/bench/report.md)"


def fmt(x, unit="", scale=1.0, digits=3):
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "—"
    return f"{x * scale:.{digits}f}{(' ' + unit) if unit else ''}"


#: Scenarios with an object whose whole runs the transient figures pool.
CONTACT_RUNS = ("spring_force", "contact_loss", "grasp_cycles", "force_control",
                *(suite._stiffness(n).name for n in suite.S.OBJECTS))


def transients_section(results: dict) -> list[str]:
    """The target table of the transients issue, each figure over whole runs
    from the first true contact on (no settle window), then onset (the first
    ``metrics.ONSET_WINDOW`` s of each contact) and steady state apart."""
    T = M.TRANSIENT_TARGETS
    runs = [(n, results[n][1]) for n in CONTACT_RUNS if n in results]
    if not runs:
        return []
    per = {n: M.force_whole_run(r) for n, r in runs}
    ev = {n: M.contact_events(r) for n, r in runs}
    errs, inside = [], []
    for n, r in runs:
        k = r.t >= M.first_contact(r)
        e = np.abs(r["est.F_e"] - r["true_F_e"])[k]
        errs.append(e)
        inside.append(e <= 2.0 * r["est.F_e_sigma"][k])
    e = np.concatenate(errs)
    cov = float(np.concatenate(inside).mean())
    worst = max(per, key=lambda n: per[n]["all"]["max"])
    lat = [x for n in ev for x in ev[n]["onset_latencies"]]
    lines = ["", "## Transients: impacts, end stops, contact flags (whole runs)", "",
             f"Every figure from the first true contact to the end of each run, pooled over {len(runs)} runs with an "
             f"object ({', '.join(n for n, _ in runs)}); no settle window.", "",
             "| figure | measured | target |", "|---|---|---|",
             f"| F_e error max, including onset and stop impacts | {fmt(float(e.max()), 'N')} ({worst}) | ≤ {T['F_max']} N |",
             f"| F_e error p99 | {fmt(float(np.percentile(e, 99)), 'N')} | ≤ {T['F_p99']} N |",
             f"| F_e error std (of the signed error, worst run) | "
             f"{fmt(max(p['all']['std'] for p in per.values()), 'N')} | ≤ {T['F_std']} N |"]
    cl = results.get("contact_loss")
    if cl:
        r = cl[1]
        k = r.t >= M.first_contact(r)
        for tl in cl[0].loss_times:
            k &= ~((r.t >= tl) & (r.t < tl + T["loss_latency"]))
        lines.append(f"| F_e error max in the contact-loss run outside the {T['loss_latency'] * 1e3:.0f} ms after each "
                     f"loss (the loss is a step of the true force) | "
                     f"{fmt(float(np.abs(r['est.F_e'] - r['true_F_e'])[k].max()), 'N')} | ≤ {T['F_max']} N |")
        c = M.contact_events(cl[1])
        lines.append(f"| false contact events in the contact-loss scenario | {c['false_contacts']} "
                     f"({c['at_stop_episodes']} stop episodes) | 0 |")
        lines.append(f"| false contact losses in the contact-loss scenario | {M.false_losses(r)} | 0 |")
        lines.append(f"| contact-loss latency, worst of {len(cl[2]['latencies'])} | "
                     f"{fmt(max(cl[2]['latencies']), 'ms', 1e3, 0)} | ≤ {T['loss_latency'] * 1e3:.0f} ms |")
    if lat:
        lines.append(f"| latency, true force crossing detect.mu_cd → contact, worst of {len(lat)} | "
                     f"{fmt(max(lat), 'ms', 1e3, 0)} (median {fmt(float(np.median(lat)), 'ms', 1e3, 0)}) | "
                     f"≤ {T['onset_latency'] * 1e3:.0f} ms |")
    lines.append(f"| false contacts, all {len(runs)} runs | {sum(v['false_contacts'] for v in ev.values())} | |")
    # Losses over every scenario, not only those with an object: a hand's
    # push (Fig. 17) raises contact, and its ringing could latch a loss.
    fl = {n: M.false_losses(v[1]) for n, v in results.items()}
    where = ", ".join(f"{n} {k}" for n, k in fl.items() if k)
    lines.append(f"| false contact losses, all {len(fl)} scenarios | {sum(fl.values())}"
                 f"{f' ({where})' if where else ''} | 0 |")
    lines.append(f"| coverage of ±2 F_e_sigma | {fmt(cov * 100, '%', 1, 1)} | {T['coverage'][0] * 100:.0f}–"
                 f"{T['coverage'][1] * 100:.0f} % |")
    fm = results.get("free_movement")
    if fm:
        y = fm[2]["y"]
        lines.append(f"| y error max / mean (Fig. 12) | {fmt(y['max'], '', 1e3)} / {fmt(y['mean_abs'], 'mm', 1e3)} | "
                     f"no worse than 0.23 / 0.025 mm |")
    lines.append(f"| fmi2DoStep of one period | {bench_figure(BENCH_REPORT)} | ≤ 1.5 × the step; ≤ 300 ns per step |")
    lines += ["", "Onset (first {:.0f} ms of each true contact) and steady state (the rest) apart:".format(
        M.ONSET_WINDOW * 1e3), "",
        "| run | onset max | onset p99 | steady max | steady p99 | steady std | coverage ±2σ |",
        "|---|---|---|---|---|---|---|"]
    for n, p in per.items():
        lines.append(f"| {n} | {fmt(p['onset']['max'], 'N')} | {fmt(p['onset']['p99'], 'N')} | "
                     f"{fmt(p['steady']['max'], 'N')} | {fmt(p['steady']['p99'], 'N')} | "
                     f"{fmt(p['steady']['std'], 'N')} | {fmt(p.get('coverage', float('nan')) * 100, '%', 1, 1)} |")
    return lines


def report(results: dict, cal_report: str, wall: float) -> str:
    def m(name):
        return results[name][2] if name in results else None

    lines = ["# Mechanoreception co-simulation report", "",
             "Mechanoreception.fmu, calibrated on the simulated rig, against GripperPlant.fmu's ground truth "
             "(default plant: sensor noise, offsets and quantisation, gas thermodynamics, friction all on). "
             "Generated by `bash scripts/demo.sh`.", "",
             "## Accuracy", "", "| quantity | measured | bar | paper, on hardware |", "|---|---|---|---|"]
    fm, sf = m("free_movement"), m("spring_force")
    if fm:
        lines.append(f"| y error, max (Fig. 12) | {fmt(fm['y']['max'], 'mm', 1e3)} | ≤ 0.5 mm | 0.95 mm |")
        lines.append(f"| y error, mean (Fig. 12) | {fmt(fm['y']['mean_abs'], 'mm', 1e3)} | ≤ 0.12 mm | 0.238 mm |")
        lines.append(f"| y error, std (Fig. 12) | {fmt(fm['y']['std'], 'mm', 1e3)} | | 0.236 mm |")
    if sf:
        # Whole run from the first contact on, no settle window (transients issue).
        w = M.force_whole_run(results["spring_force"][1])["all"]
        lines.append(f"| F_e error, std (Fig. 13, whole run) | {fmt(w['std'], 'N')} | ≤ 0.6 N | 1.233 N |")
        lines.append(f"| F_e error, max (Fig. 13, whole run) | {fmt(w['max'], 'N')} | ≤ 1.1 N | 2.181 N |")
        lines.append(f"| F_e error, mean (Fig. 13, whole run) | {fmt(w['mean'], 'N')} | | 0.189 N |")
    cl, gc = m("contact_loss"), m("grasp_cycles")
    if cl:
        lat = max(cl["latencies"])
        lines.append(f"| contact-loss latency, worst of {len(cl['latencies'])} (Fig. 18) | {fmt(lat, 'ms', 1e3, 0)} | ≤ 20 ms | |")
    if gc:
        lines.append(f"| false contact-loss alarms, {gc['contacts']} grasp/hold/release cycles | {gc['alarms']} | 0 | |")
    stiff = [(n, results[c.name][2]) for n in suite.S.OBJECTS for c in [suite._stiffness(n)] if c.name in results]
    if stiff:
        worst = max(s["rel_error"] for n, s in stiff if n != "rigid cube")
        lines.append(f"| stiffness error, springs and sponges, worst (Fig. 16) | {fmt(worst * 100, '%', 1, 1)} | ≤ 15 % | |")
        lines += ["", "## Object stiffness (Fig. 16)", "",
                  "Per-finger stiffness: the estimator's fit of ΔF_e against Δx_f after contact; truth is the same fit "
                  "on the plant's true force and penetration.", "",
                  "| object | estimated | true | error | valid |", "|---|---|---|---|---|"]
        for n, s in stiff:
            lines.append(f"| {n} | {fmt(s['estimated'], 'N/mm', 1e-3)} | {fmt(s['true'], 'N/mm', 1e-3)} | "
                         f"{fmt(s['rel_error'] * 100, '%', 1, 1)} | {'yes' if s['valid'] else 'no (travel ' + fmt(s['travel'], 'mm', 1e3) + ')'} |")
        est_rank = [n for n, _ in sorted(stiff, key=lambda x: x[1]["estimated"])]
        true_rank = [n for n, _ in sorted(stiff, key=lambda x: x[1]["true"])]
        lines.append("")
        lines.append(f"Ranking, softest first: {' < '.join(est_rank)} ({'same as' if est_rank == true_rank else 'DIFFERS from'} the true ranking).")
    lines += transients_section(results)
    lines += ["", "## Passive squeeze and open (Fig. 17)", "",
              "| equilibrium | phase | ΔP1 | ΔP2 | Δy | Δx_f | ΔF_e (true) |", "|---|---|---|---|---|---|---|"]
    for case, label in (("passive_y0", "y = 0"), ("passive_y6", "y = 6 mm")):
        d = m(case)
        if d:
            for ph in ("squeeze", "open"):
                x = d[ph]
                lines.append(f"| {label} | {ph} | {fmt(x['P1'], 'kPa', 1e-3, 2)} | {fmt(x['P2'], 'kPa', 1e-3, 2)} | "
                             f"{fmt(x['y'], 'mm', 1e3, 2)} | {fmt(x['x_f'], 'mm', 1e3, 2)} | {fmt(x['F_e'], 'N', 1, 2)} ({fmt(x['true_F_e'], 'N', 1, 2)}) |")
    lines += ["", "The paper: squeezing gives ΔP1 < 0, ΔP2 > 0, Δy > 0, Δx_f < 0, ΔF_e < 0; opening the opposite.", ""]
    lines += ["## Contour scanning (Fig. 19), leak, closed loop", "", "| scenario | figure |", "|---|---|"]
    for case in ("contour_tapered", "contour_waved"):
        d = m(case)
        if d:
            lines.append(f"| {case.replace('_', ' ')} | x_f − surface: max {fmt(d['x_f']['max'], 'mm', 1e3)}, mean {fmt(d['x_f']['mean_abs'], 'mm', 1e3)} over a {fmt(d['span'], 'mm', 1e3, 1)} span |")
    lk, sh = m("leak"), m("sealed_hold")
    if lk:
        lines.append(f"| passive-chamber leak | leak_suspected {fmt(lk['time'], 's', 1, 1)} after sealing (P2 lost {fmt(lk['P2_drop'], 'kPa', 1e-3, 1)}) |")
    if sh:
        lines.append(f"| sealed hold, no leak | leak_suspected {'raised (FALSE ALARM)' if sh['flagged'] else 'never raised'} |")
    fc = m("force_control")
    if fc:
        lines.append(f"| force-controlled grasp at 4 N | true grip force: mean deviation {fmt(fc['true_F']['mean'], 'N')}, max {fmt(fc['true_F']['max'], 'N')} |")
    lines += ["", "## Calibration (Fig. 10-11)", "", "```", cal_report.strip(), "```", "",
              f"Total wall time {wall:.1f} s.", ""]
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="target/demo", type=pathlib.Path)
    ap.add_argument("--only", nargs="*", help="scenario names (default: all)")
    args = ap.parse_args()
    for f in (ESTIMATOR_FMU, PLANT_FMU):
        if not f.is_file():
            sys.exit(f"{f} is missing: run `cargo run --release -p fmu-build` first")
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    print("calibrating on the simulated rig (Fig. 10-11: displacement, force; the piston area; thermal step)")
    work = out / "work"
    shutil.rmtree(work, ignore_errors=True)
    fmu, cal, cal_report = suite.calibrated_fmu(work)
    for png in (work / "calibration").glob("*.png"):
        shutil.copy(png, out / png.name)
    shutil.copy(cal, out / "calibration.toml")
    print("  " + cal_report.strip().replace("\n", "\n  "))
    cases = [c for c in suite.CASES if not args.only or c.name in args.only]
    results = {}
    print(f"co-simulating {len(cases)} scenarios at 1 ms")
    for case in cases:
        sc, r, m = suite.run(case, fmu, progress=progress_bar(case.name))
        r.to_csv(out / f"{case.name}.csv")
        plot(r, sc.title, out / f"{case.name}.png")
        results[case.name] = (sc, r, m)
    text = report(results, cal_report, time.monotonic() - t0)
    (out / "report.md").write_text(text)
    print(f"\nwrote {out}/report.md, {len(cases)} CSV files and plots")
    print("\n".join(l for l in text.splitlines() if l.startswith("| ") and "|---" not in l)[:3000])


if __name__ == "__main__":
    main()
