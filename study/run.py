"""Spreads the units of a study over dask.distributed workers.

A ``LocalCluster`` of worker processes (one thread each: the FMUs and the
master are CPU-bound, and each process keeps its own extracted FMUs and
instances) is made unless an existing scheduler's address is given. Each
unit is one task (``pipeline.run_unit``); its result is plain data. Rows are
sorted by unit and scenario, so the table does not depend on which worker
ran what, nor in which order the tasks finished.
"""
from __future__ import annotations

import logging
import sys
import time
from dataclasses import dataclass

from study.pipeline import Config, UnitResult, run_unit


@dataclass
class StudyResult:
    rows: list
    units: list            # UnitResult without traces, by index
    wall: float
    workers: int


def _progress(done: int, total: int, t0: float, refused: int, out=sys.stderr):
    el = time.monotonic() - t0
    eta = el / done * (total - done) if done else float("nan")
    bar = "#" * int(30 * done / total) + "." * (30 - int(30 * done / total))
    end = "\n" if done == total or not out.isatty() else ""
    out.write(f"\r  units [{bar}] {done}/{total}  {el:6.1f} s elapsed, ETA {eta:6.1f} s"
              f"{f', {refused} calibration(s) refused' if refused else ''}{end}")
    out.flush()


def failed_unit(cfg: Config, i: int, e: Exception) -> UnitResult:
    """A unit whose task raised (not a refused calibration: a tool or FMU
    error): its rows say so, and the command exits 1 after writing the rest."""
    from study.pipeline import specs, unit_params, unit_seed

    msg = "error: " + " ".join(f"{type(e).__name__}: {e}".split())
    rows = [{"unit": i, "seed": unit_seed(cfg.seed, i), "scenario": s.name, "calibration": msg} for s in specs(cfg)]
    return UnitResult(i, rows, unit_params(cfg, i), msg)


def run_study(cfg: Config, units: int, workers: int = 2, scheduler: str | None = None,
              progress: bool = True) -> StudyResult:
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler:
        client = Client(scheduler, timeout="30s")
    else:
        # The workers log at CRITICAL only. A unit that fails reaches this
        # process as its task's exception and is written into its rows
        # (failed_unit), and a worker that dies fails its task the same way,
        # so the workers' own ERROR lines add nothing. What they did print,
        # at the end of a 200-unit run on a loaded machine, was two
        # "Failed to communicate with scheduler during heartbeat" tracebacks
        # (CommClosedError): a heartbeat in flight while the cluster closed,
        # after every result was in.
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.CRITICAL)
        client = Client(cluster)
    try:
        n_workers = len(client.scheduler_info(n_workers=-1)["workers"]) if scheduler else workers
        t0 = time.monotonic()
        # pure=False: every unit is its own task even if two configs hash alike.
        futures = [client.submit(run_unit, cfg, i, pure=False, key=f"unit-{cfg.seed}-{i}") for i in range(units)]
        index = {f.key: i for i, f in enumerate(futures)}
        results: list[UnitResult] = []
        refused = 0
        for fut in as_completed(futures):
            try:
                res = fut.result()
            except Exception as e:  # noqa: BLE001 - one broken unit must not lose the batch
                res = failed_unit(cfg, index[fut.key], e)
            results.append(res)
            refused += res.calibration != "ok"
            if progress:
                _progress(len(results), units, t0, refused)
        wall = time.monotonic() - t0
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    results.sort(key=lambda u: u.index)
    rows = [row for u in results for row in u.rows]
    return StudyResult(rows=rows, units=results, wall=wall, workers=n_workers)
