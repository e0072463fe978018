"""Heading control of EelSwimmer: the FMU is the plant of a closed loop driven step by
step from fmpy, the controller is designed with python-control.

1. Identification around the steady swim: from a straight swim, a step of
   `gait.turn_curvature` (K_turn), and a least-squares fit of a first-order-plus-
   integrator model  psi(s) / K_turn(s) = K / (s (tau s + 1))  to the heading.
2. Design: the controller sees the heading averaged over the last gait period (a
   moving average over exactly one period removes the heading's oscillation at the
   beat frequency and its harmonics). That filter and the sample-and-hold are
   modelled as a delay of (T + h) / 2 (Pade approximation); a PI controller is
   placed for a phase margin of 60 degrees; python-control reports the margins and
   the closed-loop step response of the linear model.
3. Tracking: heading set-point 0, then +90 degrees, then -45 degrees, with the
   turn curvature saturated at +-U_MAX and a clamped integrator (anti-windup).

Sign convention (docs/model.md): a positive turn curvature turns the swimmer
clockwise (its heading decreases), so the identified gain K is negative.

    .venv/bin/python examples/heading_control.py [--fmu target/fmu/EelSwimmer.fmu] [--out out]

writes out/heading_control.png (heading against time, and the path) and prints the
model, the design and the measured settling times.
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import control
import numpy as np
from eelswimmer import Swimmer
from scipy.optimize import brentq, curve_fit

from heading_pi import HeadingPI

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = ROOT / "target" / "fmu" / "EelSwimmer.fmu"

FREQUENCY = 4.0 / 3.0  # Hz: the paper's initial gait (T = 0.75 s), the FMU's default
STEP = 0.05  # s: communication and controller sample period (T / STEP = 15 samples)
WARM_SPEED = 0.75  # m/s: initial.speed, close to the steady swim (about 0.78 m/s)
U_MAX = 1.0  # 1/m: bound on the commanded turn curvature
IDENT_STEP = 0.3  # 1/m: turn curvature of the identification step
IDENT_START = 6.0  # s: straight swim before the step
IDENT_LENGTH = 6.0  # s: recorded response after the step
PHASE_MARGIN = 60.0  # degrees
TI_OVER_CROSSOVER = 10.0  # integral time = TI_OVER_CROSSOVER / crossover frequency
TOLERANCE_DEG = 5.0  # settled: within this of the set-point from then on

# (start time s, set-point degrees): the set-point profile, 0 then +90 then -45.
PROFILE = [(0.0, 0.0), (6.0, 90.0), (20.0, -45.0)]
STOP_TIME = 34.0


class Plant:
    """EelSwimmer.fmu as an FMI 2.0 co-simulation slave stepped by fmpy (through the
    package's `eelswimmer.Swimmer`), reading OUTPUTS."""

    OUTPUTS = ("head.heading", "head.x", "head.y", "head.forward_speed")

    def __init__(self, fmu: str | Path, start_values: dict[str, float] | None = None,
                 instance_name: str = "plant"):
        values = {"initial.speed": WARM_SPEED, "gait.frequency": FREQUENCY, **(start_values or {})}
        self.swimmer = Swimmer(values, fmu=fmu, instance_name=instance_name)

    @property
    def time(self) -> float:
        return self.swimmer.time

    def set(self, values: dict[str, float]) -> None:
        self.swimmer.set(values)

    def outputs(self) -> dict[str, float]:
        return dict(zip(self.OUTPUTS, self.swimmer.get(self.OUTPUTS)))

    def step(self, h: float) -> None:
        self.swimmer.step(h)

    def close(self) -> None:
        self.swimmer.close()


def open_loop_response(fmu, turn: float, t_step: float, length: float, h: float = STEP):
    """Heading samples (t, psi) of a straight swim with K_turn stepped to `turn` at t_step."""
    plant = Plant(fmu)
    times, headings = [], []
    n = round((t_step + length) / h)
    for k in range(n + 1):
        t = k * h
        times.append(t)
        headings.append(plant.outputs()["head.heading"])
        if k == n:
            break
        plant.set({"gait.turn_curvature": turn if t >= t_step - 1e-9 else 0.0})
        plant.step(h)
    plant.close()
    return np.array(times), np.array(headings)


def first_order_integrator_step(t, gain, tau, psi0, turn):
    """Heading of K/(s(tau s+1)) after a step of size `turn` at t = 0 (psi0 before)."""
    t = np.maximum(t, 0.0)
    return psi0 + gain * turn * (t - tau * (1.0 - np.exp(-t / tau)))


@dataclass
class PlantModel:
    gain: float  # rad/s per 1/m (negative: positive K_turn turns clockwise)
    tau: float  # s
    fit_rms: float  # rad, residual of the fit (the heading's beat oscillation, mostly)


def identify(fmu) -> PlantModel:
    t, psi = open_loop_response(fmu, IDENT_STEP, IDENT_START, IDENT_LENGTH)
    after = t >= IDENT_START
    tt, yy = t[after] - IDENT_START, psi[after]
    # The heading swings at the beat frequency: fit whole periods only, so the
    # swing averages out of the fitted trend.
    period = 1.0 / FREQUENCY
    keep = tt <= math.floor(tt[-1] / period) * period + 1e-9
    tt, yy = tt[keep], yy[keep]

    def model(t_, gain, tau, psi0):
        return first_order_integrator_step(t_, gain, tau, psi0, IDENT_STEP)

    (gain, tau, psi0), _ = curve_fit(model, tt, yy, p0=(-0.8, 0.5, yy[0]),
                                     bounds=([-20.0, 1e-4, -1.0], [20.0, 10.0, 1.0]))
    rms = float(np.sqrt(np.mean((model(tt, gain, tau, psi0) - yy) ** 2)))
    return PlantModel(gain=float(gain), tau=float(tau), fit_rms=rms)


@dataclass
class Design:
    kp: float  # 1/m per rad
    ti: float  # s
    crossover: float  # rad/s
    phase_margin: float  # degrees, measured on the linear loop
    gain_margin_db: float
    overshoot: float  # percent, linear closed-loop step
    settling_time: float  # s, linear closed-loop step (2 %)


def loop_delay(h: float = STEP) -> float:
    """Moving average over one gait period (group delay T/2) plus sample-and-hold (h/2)."""
    return 0.5 / FREQUENCY + 0.5 * h


def plant_tf(model: PlantModel):
    s = control.tf("s")
    num, den = control.pade(loop_delay(), 3)
    return model.gain / (s * (model.tau * s + 1)) * control.tf(num, den)


def design(model: PlantModel) -> Design:
    g = plant_tf(model)
    sign = math.copysign(1.0, model.gain)  # negative plant gain: negative controller gain

    def phase_error(w):
        ti = TI_OVER_CROSSOVER / w
        c = sign * (1 + 1 / (1j * w * ti))
        loop = c * g(1j * w)
        return math.degrees(np.angle(-loop)) - PHASE_MARGIN  # phase + 180, unwrapped here

    # The phase falls monotonically with frequency (integrator, lag, delay): bracket the
    # frequency where the margin is PHASE_MARGIN and solve.
    grid = np.logspace(-3, 1.5, 200)
    upper = next(w for w in grid if phase_error(w) < 0)
    wc = brentq(phase_error, grid[0], upper)
    ti = TI_OVER_CROSSOVER / wc
    c_unit = sign * (1 + 1 / (1j * wc * ti))
    kp = sign / abs(c_unit * g(1j * wc))
    s = control.tf("s")
    c = kp * (1 + 1 / (ti * s))
    loop = c * g
    gm, pm, _, _ = control.margin(loop)
    closed = control.feedback(loop, 1)
    info = control.step_info(closed, T=np.linspace(0, 60, 6001))
    return Design(kp=float(kp), ti=float(ti), crossover=float(wc), phase_margin=float(pm),
                  gain_margin_db=float(20 * np.log10(gm)) if np.isfinite(gm) else math.inf,
                  overshoot=float(info["Overshoot"]), settling_time=float(info["SettlingTime"]))


def setpoint_at(t: float, profile=PROFILE) -> float:
    """Set-point (rad) in force at time t."""
    value = profile[0][1]
    for start, deg in profile:
        if t >= start - 1e-9:
            value = deg
    return math.radians(value)


def closed_loop(fmu, d: Design, profile=PROFILE, stop_time: float = STOP_TIME, h: float = STEP):
    """Runs the loop; returns arrays of time, heading, period-averaged heading,
    set-point, command, x, y."""
    plant = Plant(fmu)
    pi = HeadingPI(d.kp, d.ti, h, round(1.0 / FREQUENCY / h), U_MAX)
    rec = {k: [] for k in ("time", "heading", "mean_heading", "setpoint", "turn", "x", "y")}
    n = round(stop_time / h)
    for k in range(n + 1):
        t = k * h
        out = plant.outputs()
        r = setpoint_at(t, profile)
        u = pi.update(r, out["head.heading"])
        for key, value in (("time", t), ("heading", out["head.heading"]),
                           ("mean_heading", pi.mean_heading()), ("setpoint", r),
                           ("turn", u), ("x", out["head.x"]), ("y", out["head.y"])):
            rec[key].append(value)
        if k == n:
            break
        plant.set({"gait.turn_curvature": u})
        plant.step(h)
    plant.close()
    return {k: np.array(v) for k, v in rec.items()}


def segment_settling(t: np.ndarray, signal: np.ndarray, setpoints: list[float],
                     starts: list[float], tolerance: float) -> list[float | None]:
    """For each set-point segment: time after its start from which `signal` stays within
    `tolerance` of the set-point until the segment ends (None if it is not inside at the end)."""
    result = []
    ends = starts[1:] + [t[-1] + 1e-9]
    for start, end, target in zip(starts, ends, setpoints):
        seg = (t >= start - 1e-9) & (t < end - 1e-9)
        inside = np.abs(signal[seg] - target) <= tolerance
        if not inside[-1]:
            result.append(None)
            continue
        outside = np.nonzero(~inside)[0]
        first_in = 0 if outside.size == 0 else outside[-1] + 1
        result.append(float(t[seg][first_in] - start))
    return result


def settling_times(rec, profile=PROFILE, tolerance_deg: float = TOLERANCE_DEG, signal="heading"):
    """Settling of the heading `signal` (rad) into each segment of `profile` (start, degrees)."""
    return segment_settling(rec["time"], np.degrees(rec[signal]), [p[1] for p in profile],
                            [p[0] for p in profile], tolerance_deg)


def plot(rec, path: Path, profile=PROFILE,
         title: str = "Heading control of EelSwimmer (PI on the turn curvature)",
         dpi: int = 110) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8))
    t = rec["time"]
    ax1.plot(t, np.degrees(rec["heading"]), lw=0.8, color="tab:blue", label="heading")
    ax1.plot(t, np.degrees(rec["mean_heading"]), lw=1.6, color="tab:orange",
             label="heading, mean over a gait period (fed back)")
    ax1.step(t, np.degrees(rec["setpoint"]), where="post", color="k", ls="--", label="set-point")
    ax1.set_xlabel("time (s)")
    ax1.set_ylabel("heading (degrees)")
    ax1.set_title(title)
    ax1.grid(alpha=0.3)
    ax1.legend(loc="lower left", fontsize=8)
    ax1b = ax1.twinx()
    ax1b.plot(t, rec["turn"], color="tab:green", lw=0.8, alpha=0.7)
    ax1b.set_ylabel("gait.turn_curvature (1/m)", color="tab:green")
    ax2.plot(rec["x"], rec["y"], lw=1.0, color="tab:blue")
    for (start, deg) in profile:
        i = int(np.searchsorted(t, start - 1e-9))
        ax2.plot(rec["x"][i], rec["y"][i], "o", color="k", ms=4)
        ax2.annotate(f"t = {start:g} s, set-point {deg:+g} deg", (rec["x"][i], rec["y"][i]),
                     textcoords="offset points", xytext=(6, 6), fontsize=8)
    ax2.plot(rec["x"][-1], rec["y"][-1], "s", color="tab:red", ms=4)
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.set_xlabel("x (m)")
    ax2.set_ylabel("y (m)")
    ax2.set_title("Path of the nose")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def parse_profile(text: str):
    """'0:0,6:90,20:-45' -> [(0.0, 0.0), (6.0, 90.0), (20.0, -45.0)]"""
    return [tuple(float(x) for x in item.split(":")) for item in text.split(",")]


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--out", default="out", help="directory for the PNG and the JSON summary")
    ap.add_argument("--stop-time", type=float, default=STOP_TIME)
    ap.add_argument("--profile", type=parse_profile, default=PROFILE,
                    help="set-points as start:degrees,... (default 0:0,6:90,20:-45)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    model = identify(args.fmu)
    d = design(model)
    rec = closed_loop(args.fmu, d, args.profile, args.stop_time)
    settle = settling_times(rec, args.profile)
    settle_mean = settling_times(rec, args.profile, signal="mean_heading")
    plot(rec, out / "heading_control.png", args.profile)
    summary = {"model": asdict(model), "design": asdict(d), "profile": args.profile,
               "settling_time_heading": settle, "settling_time_mean_heading": settle_mean,
               "max_abs_turn": float(np.max(np.abs(rec["turn"])))}
    (out / "heading_control.json").write_text(json.dumps(summary, indent=2))
    print(f"plant: psi/K_turn = {model.gain:.4f} / (s ({model.tau:.4f} s + 1)) rad/(1/m), "
          f"delay {loop_delay():.3f} s modelled; fit rms {math.degrees(model.fit_rms):.2f} deg")
    print(f"PI: Kp = {d.kp:.4f} 1/m per rad, Ti = {d.ti:.3f} s; crossover {d.crossover:.3f} rad/s, "
          f"phase margin {d.phase_margin:.1f} deg, gain margin {d.gain_margin_db:.1f} dB; "
          f"linear step: overshoot {d.overshoot:.1f} %, settling {d.settling_time:.2f} s")
    for (start, deg), ts, tm in zip(args.profile, settle, settle_mean):
        print(f"set-point {deg:+6.1f} deg from t = {start:5.1f} s: heading within "
              f"{TOLERANCE_DEG:g} deg after {ts if ts is None else round(ts, 2)} s "
              f"(period-mean heading after {tm if tm is None else round(tm, 2)} s)")
    print(f"wrote {out / 'heading_control.png'}")
    return summary


if __name__ == "__main__":
    main()
