"""A central pattern generator drives the swimmer: the chain of eight coupled phase
oscillators of examples/cpg_fmu.py, built as an FMU with pythonfmu, joined to
EelSwimmer.fmu in libcosim (through libcosimpy), each oscillator's output connected to
one curvature control point of gait law 4:

    CentralPatternGenerator.curvature_i -> EelSwimmer.gait.curvature[i],  i = 1..8

EelSwimmer runs gait.law = 4 (curvature at control points, interpolated along the body
by a cubic spline); its gait.frequency is set to the oscillators' frequency, which under
law 4 only paces the cycle outputs (cycle.mean_speed...). The oscillators start out of
step and at zero amplitude, lock into a wave travelling tail-wards, and the swimmer
swims.

    .venv/bin/python examples/cpg.py [--fmu target/fmu/EelSwimmer.fmu] [--out out]
                                     [--stop-time 20] [--picture docs/images/cpg.png]

builds out/CentralPatternGenerator.fmu, runs the system and writes out/cpg.png (or the
--picture path).
"""
from __future__ import annotations

import argparse
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DEFAULT_FMU = HERE.parent / "target" / "fmu" / "EelSwimmer.fmu"
SEGMENTS = 8
STEP = 0.01  # s, communication step
STOP_TIME = 20.0  # s
# The oscillators: 1 Hz, one wavelength per body length (dphi = 2 pi / 7 between the
# control points L/7 apart), curvature amplitude growing from 2 to 8 1/m towards the
# tail, starting out of step (a phase step of 1 rad instead of -2 pi / 7).
CPG = {
    "frequency": 1.0,
    "phase_lag": 2.0 * math.pi / 7.0,
    "coupling": 10.0,
    "gain": 20.0,
    "amplitude_head": 2.0,
    "amplitude_tail": 8.0,
    "initial_spread": 1.0,
}


def build_cpg_fmu(dest: Path) -> Path:
    """`pythonfmu build` of examples/cpg_fmu.py."""
    dest.mkdir(parents=True, exist_ok=True)
    subprocess.run([sys.executable, "-m", "pythonfmu", "build",
                    "-f", str(HERE / "cpg_fmu.py"), "-d", str(dest)],
                   check=True, capture_output=True, text=True)
    return dest / "CentralPatternGenerator.fmu"


def value_references(fmu: Path) -> dict[str, int]:
    from fmpy import read_model_description

    return {v.name: v.valueReference for v in read_model_description(str(fmu)).modelVariables}


def run_system(eel_fmu: Path, cpg_fmu: Path, stop_time: float = STOP_TIME, h: float = STEP,
               cpg: dict | None = None) -> dict:
    """Runs the two connected FMUs in libcosim; returns arrays of time, nose and tail
    positions, forward speed, the last cycle's mean speed, the curvatures the swimmer
    received (time x 8) and the oscillators' phase error."""
    from libcosimpy import CosimConstants
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    cpg = {**CPG, **(cpg or {})}
    log_output_level(CosimLogLevel.WARNING)
    eel_vr, cpg_vr = value_references(eel_fmu), value_references(cpg_fmu)
    execution = CosimExecution.from_step_size(round(h * 1e9))
    eel_slave = CosimLocalSlave(fmu_path=str(eel_fmu), instance_name="eel")
    cpg_slave = CosimLocalSlave(fmu_path=str(cpg_fmu), instance_name="cpg")
    eel = execution.add_local_slave(eel_slave)
    osc = execution.add_local_slave(cpg_slave)
    assert eel >= 0 and osc >= 0, "libcosim could not load the FMUs"
    initial = [
        execution.integer_initial_value(eel, eel_vr["gait.law"], 4),
        execution.real_initial_value(eel, eel_vr["gait.frequency"], cpg["frequency"]),
    ] + [execution.real_initial_value(osc, cpg_vr[name], value) for name, value in cpg.items()]
    assert all(initial), "libcosim refused an initial value"
    connections = [
        execution.connect_real_variables(osc, cpg_vr[f"curvature_{i}"],
                                         eel, eel_vr[f"gait.curvature[{i}]"])
        for i in range(1, SEGMENTS + 1)
    ]
    assert connections == [CosimConstants.success] * SEGMENTS, "libcosim refused a connection"
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    scalars = ("head.x", "head.y", "tail.x", "tail.y", "head.forward_speed",
               "cycle.mean_speed", "head.heading")
    eel_out = [eel_vr[n] for n in scalars]
    curvature_in = [eel_vr[f"gait.curvature[{i}]"] for i in range(1, SEGMENTS + 1)]
    rec = {k: [] for k in ("time",) + scalars + ("curvature", "phase_error")}
    try:
        for k in range(round(stop_time / h)):
            if not execution.step(1):
                raise RuntimeError(f"libcosim step at t = {k * h} failed: {execution.status()}")
            rec["time"].append((k + 1) * h)
            for name, value in zip(scalars, observer.last_real_values(eel, eel_out)):
                rec[name].append(value)
            rec["curvature"].append(observer.last_real_values(eel, curvature_in))
            rec["phase_error"].append(observer.last_real_values(osc, [cpg_vr["phase_error"]])[0])
        execution.stop()
    finally:
        del eel_slave, cpg_slave
    return {k: np.array(v) for k, v in rec.items()}


def mean_speed(rec: dict, last: float = 3.0) -> float:
    """Mean forward speed of the nose over the last `last` seconds, from its path, m/s."""
    t, x, y = rec["time"], rec["head.x"], rec["head.y"]
    i = int(np.searchsorted(t, t[-1] - last))
    return float(math.hypot(x[-1] - x[i], y[-1] - y[i]) / (t[-1] - t[i]))


def plot(rec: dict, path: Path, dpi: int = 110) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplot_mosaic([["k", "path"], ["e", "path"]], figsize=(13, 5.2),
                                   height_ratios=[2, 1], width_ratios=[1.2, 1],
                                   layout="constrained")
    ax1, ax3, ax2 = axes["k"], axes["e"], axes["path"]
    t, k = rec["time"], rec["curvature"]
    image = ax1.imshow(k.T, aspect="auto", origin="lower", cmap="coolwarm",
                       extent=(0.0, t[-1], 0.5, SEGMENTS + 0.5),
                       vmin=-np.abs(k).max(), vmax=np.abs(k).max(), interpolation="nearest")
    ax1.set_ylabel("control point\n(1 nose, 8 tail tip)")
    ax1.set_title("Curvatures the CPG sends to gait.curvature[1..8]", fontsize=10)
    fig.colorbar(image, ax=ax1, label="curvature (1/m)", pad=0.01)
    ax3.semilogy(t, np.maximum(rec["phase_error"], 1e-12), color="k", lw=0.9)
    ax3.set_xlim(0.0, t[-1])
    ax3.set_xlabel("time (s)")
    ax3.set_ylabel("phase error (rad)")
    ax3.grid(alpha=0.3)
    ax3b = ax3.twinx()
    ax3b.plot(t, rec["head.forward_speed"], color="tab:blue", lw=0.6, alpha=0.7)
    ax3b.plot(t, rec["cycle.mean_speed"], color="tab:blue", lw=1.6)
    ax3b.set_ylabel("speed (m/s)", color="tab:blue")
    ax2.plot(rec["head.x"], rec["head.y"], lw=1.0, color="tab:blue", label="nose")
    ax2.plot(rec["tail.x"], rec["tail.y"], lw=0.6, color="tab:orange", label="tail tip")
    ax2.plot(rec["head.x"][-1], rec["head.y"][-1], "s", color="tab:red", ms=4)
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_xlabel("x (m)")
    ax2.set_ylabel("y (m)")
    ax2.set_title(f"Path over {t[-1]:g} s; mean speed over the last 3 s "
                  f"{mean_speed(rec):.3f} m/s", fontsize=10)
    ax2.grid(alpha=0.3)
    ax2.legend(loc="best", fontsize=8)
    fig.suptitle("libcosim: EelSwimmer.fmu (gait law 4) driven by a chain of eight coupled "
                 "phase oscillators (pythonfmu)\nlower left: the oscillators' phase error "
                 "(black), the nose's forward speed and cycle.mean_speed (blue)", fontsize=10)
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--out", default="out")
    ap.add_argument("--stop-time", type=float, default=STOP_TIME)
    ap.add_argument("--picture", help="where to write the picture (default OUT/cpg.png)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    cpg_fmu = build_cpg_fmu(out)
    rec = run_system(Path(args.fmu), cpg_fmu, args.stop_time)
    picture = Path(args.picture) if args.picture else out / "cpg.png"
    plot(rec, picture)
    speed = mean_speed(rec)
    print(f"libcosim: EelSwimmer (law 4) + CentralPatternGenerator (pythonfmu), "
          f"{args.stop_time:g} s")
    print(f"nose from (0, 0) to ({rec['head.x'][-1]:.3f}, {rec['head.y'][-1]:.3f}) m; "
          f"mean speed over the last 3 s {speed:.3f} m/s; last cycle.mean_speed "
          f"{rec['cycle.mean_speed'][-1]:.3f} m/s; phase error {rec['phase_error'][-1]:.2e} rad")
    print(f"wrote {cpg_fmu} and {picture}")
    return {"record": rec, "mean_speed": speed, "cpg_fmu": cpg_fmu, "picture": picture}


if __name__ == "__main__":
    # pythonfmu 0.7.0's export library frees its state twice at process exit; the
    # workaround of the tests releases it at interpreter exit instead.
    sys.path.insert(0, str(HERE.parent / "tests" / "python"))
    import pythonfmu_exit

    pythonfmu_exit.install()
    main()
