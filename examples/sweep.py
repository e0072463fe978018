"""Mean speed and swimming efficiency of EelSwimmer over a grid of gait frequency and
amplitude (and optionally wavelength), each grid point an independent FMU run,
distributed with Dask.

    .venv/bin/python examples/sweep.py                      # LocalCluster, 2 workers
    .venv/bin/python examples/sweep.py --scheduler tcp://host:8786   # an existing cluster
    .venv/bin/python examples/sweep.py --sequential         # no Dask, one process

The FMU's bytes are sent to the workers (`Client.scatter`), so a remote cluster needs
no shared file system, only the Python packages (fmpy, numpy). Each run starts
straight at `initial.speed` (a warm start near the steady swim, so a few simulated
seconds suffice) and reports the metrics of the last completed gait cycle
(`cycle.mean_speed`, `cycle.efficiency`, `cycle.strouhal`); further runs,
each warm-started at the previous one's final speed, bring slow gaits close to their
steady swim too (the CSV's speed_change says how close; the heat maps mark with * the
points still changing by more than 1 % per cycle). Writes sweep.csv and
sweep.png (heat maps, one row per wavelength) into --out.
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import itertools
import os
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = ROOT / "target" / "fmu" / "EelSwimmer.fmu"

FREQUENCIES = [0.75, 1.0, 1.25, 1.5, 1.75, 2.0]  # Hz
AMPLITUDES = [0.04, 0.06, 0.08, 0.10, 0.12]  # m, gait.amplitude (law 1)
WAVELENGTHS = [1.0]  # m
DURATION = 10.0  # s of simulated time per pass
PASSES = 4  # runs per grid point, each warm-started at the previous one's final speed
STEP = 0.05  # s, communication step
WARM_SPEED = 0.3  # m/s, initial.speed of the first pass
UNSTEADY = 0.01  # speed_change above this: marked with * in the heat maps


@dataclass(frozen=True)
class Point:
    frequency: float
    amplitude: float
    wavelength: float


@dataclass(frozen=True)
class Result:
    frequency: float
    amplitude: float
    wavelength: float
    mean_speed: float  # m/s, over the last completed cycle
    efficiency: float  # eta_f over the last completed cycle
    strouhal: float
    cycles: int  # completed cycles in the last pass
    speed_change: float  # |last - previous cycle's mean speed| / last: how steady it is


_EXTRACTED: dict[str, str] = {}


def _fmu_dir(fmu_bytes: bytes) -> str:
    """The FMU extracted once per process (keyed by content), reused by every run there."""
    key = hashlib.sha256(fmu_bytes).hexdigest()
    if key not in _EXTRACTED:
        from fmpy import extract

        path = Path(tempfile.mkdtemp(prefix="eelswimmer-sweep-")) / "EelSwimmer.fmu"
        path.write_bytes(fmu_bytes)
        _EXTRACTED[key] = extract(str(path))
    return _EXTRACTED[key]


def _simulate(fmu_dir: str, point: Point, initial_speed: float, duration: float, step: float):
    from fmpy import simulate_fmu

    return simulate_fmu(fmu_dir, stop_time=duration, output_interval=step,
                        start_values={"gait.frequency": point.frequency,
                                      "gait.amplitude": point.amplitude,
                                      "gait.wavelength": point.wavelength,
                                      "initial.speed": initial_speed},
                        output=["cycle.mean_speed", "cycle.efficiency", "cycle.strouhal",
                                "cycle.count"])


def run_point(point: Point, fmu_bytes: bytes, duration: float = DURATION,
              step: float = STEP, passes: int = PASSES) -> Result:
    """One independent grid point: `passes` runs of `duration`, each warm-started at the
    mean speed the previous one ended with (the first at WARM_SPEED), so slow gaits do
    not report the coasting down from a too-fast start."""
    fmu_dir = _fmu_dir(fmu_bytes)
    speed = WARM_SPEED
    for _ in range(passes):
        r = _simulate(fmu_dir, point, speed, duration, step)
        last = r[-1]
        if last["cycle.count"] >= 1:
            speed = float(last["cycle.mean_speed"])
    count = r["cycle.count"]
    previous = r["cycle.mean_speed"][count == count[-1] - 1]
    change = (abs(speed - float(previous[-1])) / speed if previous.size and speed > 0
              else float("nan"))
    return Result(point.frequency, point.amplitude, point.wavelength, speed,
                  float(last["cycle.efficiency"]), float(last["cycle.strouhal"]),
                  int(last["cycle.count"]), change)


def grid(frequencies, amplitudes, wavelengths) -> list[Point]:
    return [Point(f, a, w) for w, a, f in itertools.product(wavelengths, amplitudes, frequencies)]


def run_sequential(points, fmu_bytes, duration=DURATION, step=STEP, passes=PASSES):
    return [run_point(p, fmu_bytes, duration, step, passes) for p in points]


def run_dask(points, fmu_bytes, client, duration=DURATION, step=STEP, passes=PASSES):
    """Every point a Dask task; results in grid order."""
    shared = client.scatter(fmu_bytes, broadcast=True)
    futures = client.map(run_point, points, fmu_bytes=shared, duration=duration, step=step,
                         passes=passes, pure=False)
    return client.gather(futures)


def local_client(workers: int):
    """A LocalCluster of single-threaded worker processes (fmpy runs are CPU-bound)."""
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster)


def write_csv(results, path: Path) -> None:
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(asdict(results[0])))
        w.writeheader()
        for r in results:
            w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in asdict(r).items()})


def read_csv(path: Path) -> list[Result]:
    with path.open(newline="") as f:
        return [Result(float(r["frequency"]), float(r["amplitude"]), float(r["wavelength"]),
                       float(r["mean_speed"]), float(r["efficiency"]), float(r["strouhal"]),
                       int(r["cycles"]), float(r["speed_change"])) for r in csv.DictReader(f)]


def plot(results, path: Path, title_suffix: str = "", dpi: int = 110) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    wavelengths = sorted({r.wavelength for r in results})
    freqs = sorted({r.frequency for r in results})
    amps = sorted({r.amplitude for r in results})
    fig, axes = plt.subplots(len(wavelengths), 2, figsize=(11, 4.3 * len(wavelengths)),
                             squeeze=False)
    for row, lam in zip(axes, wavelengths):
        table = {(r.frequency, r.amplitude): r for r in results if r.wavelength == lam}
        for ax, field, label, cmap in ((row[0], "mean_speed", "mean speed (m/s)", "viridis"),
                                       (row[1], "efficiency", "efficiency eta_f", "magma")):
            z = np.array([[getattr(table[(f, a)], field) for f in freqs] for a in amps])
            mesh = ax.pcolormesh(_edges(freqs), _edges(amps) * 100, z, cmap=cmap, shading="flat")
            for i, a in enumerate(amps):
                for j, f in enumerate(freqs):
                    mark = "*" if table[(f, a)].speed_change > UNSTEADY else ""
                    ax.text(f, a * 100, f"{z[i, j]:.2f}{mark}", ha="center", va="center", fontsize=7,
                            color="white" if z[i, j] < (np.nanmin(z) + np.nanmax(z)) / 2 else "black")
            fig.colorbar(mesh, ax=ax, label=label)
            ax.set_xticks(freqs)
            ax.set_yticks(np.asarray(amps) * 100)
            ax.set_xlabel("gait.frequency (Hz)")
            ax.set_ylabel("gait.amplitude (cm)")
            ax.set_title(f"{label}, wavelength {lam:g} m{title_suffix}")
        if any(r.speed_change > UNSTEADY for r in table.values()):
            row[0].annotate(f"* still changing by more than {UNSTEADY:.0%} per cycle",
                            (0, -0.16), xycoords="axes fraction", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def _edges(values):
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = (v[:-1] + v[1:]) / 2
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def _floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",")]


def main(argv=None) -> list[Result]:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--out", default="out")
    ap.add_argument("--frequencies", type=_floats, default=FREQUENCIES, help="Hz, comma-separated")
    ap.add_argument("--amplitudes", type=_floats, default=AMPLITUDES, help="m, comma-separated")
    ap.add_argument("--wavelengths", type=_floats, default=WAVELENGTHS, help="m, comma-separated")
    ap.add_argument("--duration", type=float, default=DURATION, help="simulated s per point")
    ap.add_argument("--passes", type=int, default=PASSES, help="warm-started runs per point")
    ap.add_argument("--step", type=float, default=STEP, help="communication step, s")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="address of an existing Dask scheduler")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                    help="LocalCluster worker processes (without --scheduler)")
    ap.add_argument("--sequential", action="store_true", help="run in this process, no Dask")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fmu_bytes = Path(args.fmu).read_bytes()
    points = grid(args.frequencies, args.amplitudes, args.wavelengths)

    if args.sequential:
        results = run_sequential(points, fmu_bytes, args.duration, args.step, args.passes)
    else:
        if args.scheduler:
            from dask.distributed import Client

            client = Client(args.scheduler)
        else:
            client = local_client(args.workers)
        try:
            print(f"Dask: {len(points)} runs on {client.scheduler_info()['address']} "
                  f"({len(client.scheduler_info()['workers'])} workers)")
            results = run_dask(points, fmu_bytes, client, args.duration, args.step, args.passes)
        finally:
            cluster = None if args.scheduler else client.cluster
            client.close()
            if cluster is not None:
                cluster.close()

    write_csv(results, out / "sweep.csv")
    plot(results, out / "sweep.png")
    best_speed = max(results, key=lambda r: r.mean_speed)
    best_eta = max(results, key=lambda r: r.efficiency)
    print(f"fastest: {best_speed.mean_speed:.3f} m/s at f = {best_speed.frequency:g} Hz, "
          f"A = {best_speed.amplitude:g} m, lambda = {best_speed.wavelength:g} m")
    print(f"most efficient: eta_f = {best_eta.efficiency:.3f} at f = {best_eta.frequency:g} Hz, "
          f"A = {best_eta.amplitude:g} m, lambda = {best_eta.wavelength:g} m")
    worst = max(results, key=lambda r: r.speed_change)
    print(f"least steady point: mean speed changed by {worst.speed_change:.2%} over its last "
          f"cycle (f = {worst.frequency:g} Hz, A = {worst.amplitude:g} m)")
    print(f"wrote {out / 'sweep.csv'} and {out / 'sweep.png'}")
    return results


if __name__ == "__main__":
    main()
