"""Depth and heading control of EelSwimmer together: the FMU is the plant of two closed
loops driven step by step from fmpy, the controllers are designed with python-control.

1. Identification around the steady level swim:
   - a pulse of `gait.dive_curvature` (K_dive) and the free swing after it: a
     second-order model theta(s) / K_dive(s) = b / (s^2 + a1 s + a0) fitted to the nose
     pitch (the ballast makes the pitch a lightly damped pendulum; a step alone hides
     the swing), and the depth's rate against the period-mean pitch, dz/dt = G theta
     (G close to the swimming speed, since dz/dt = V sin theta);
   - a step of `gait.turn_curvature`: the heading model of examples/heading_control.py.
   Each also records how far it moves the other loop's output (the coupling).
2. Design with python-control, as a cascade for the depth, because K_dive drives the
   pitch's acceleration and the pitch the depth's rate: an inner PD on the pitch and
   the pitch rate (each averaged twice over a gait period) with its poles placed on the
   identified model, and an outer P on the period-mean depth that commands the pitch
   set-point (bounded to +-PITCH_MAX), placed for 60 degrees of phase margin around the
   pitch loop as placed, G/s and the averaging delay. The identified model does not
   predict the inner loop well: see PITCH_NOTE. The heading has its own PI on
   `gait.turn_curvature`, designed as in examples/heading_control.py.
3. Scenario: level swim at z = 0 heading 0, then from t = 4 s hold z = -0.5 m while
   turning to +90 degrees, then from t = 22 s climb to z = -0.2 m.

Sign conventions (docs/model.md): z is up; a positive K_dive dives (the pitch, nose up
positive, decreases), so the identified pitch gain is negative; a positive turn
curvature turns clockwise (the heading decreases).

    .venv/bin/python examples/depth_control.py [--fmu target/fmu/EelSwimmer.fmu] [--out out]

writes out/depth_control.png (depth, heading, commands and the path in 3-D views) and
out/depth_control.json, and prints the models, the designs and the measured settling.
"""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path

import control
import numpy as np
from scipy.optimize import brentq, least_squares

import heading_control as hc
from heading_pi import HeadingPI

DEFAULT_FMU = hc.DEFAULT_FMU
STEP = hc.STEP  # s: communication and controller sample period
PERIOD_SAMPLES = round(1.0 / hc.FREQUENCY / STEP)  # one gait period, for the moving averages
DIVE_MAX = 1.0  # 1/m: bound on the commanded dive curvature
PITCH_MAX = math.radians(20.0)  # rad: bound on the pitch set-point of the depth loop
IDENT_DIVE = 0.05  # 1/m: dive curvature of the identification pulse
IDENT_START = 4.0  # s: level swim before the pulse
IDENT_WIDTH = 2.0  # s: length of the pulse
IDENT_LENGTH = 20.0  # s: recorded response from the pulse on
PHASE_MARGIN = 60.0  # degrees, the depth loop around the closed pitch loop
# The pitch loop: poles placed at this frequency and damping on the identified model.
# PITCH_NOTE: the identified pitch model does not predict this loop well. The level swim
# is barely stable in pitch (the ballast's pendulum, a1 ~ 0 in the fit of a large free
# swing; a shorter, smaller pulse even fits a1 < 0), so the classical margins mean little,
# and with the two period averages modelled as a delay of T + h/2 the modelled closed loop
# is unstable at 1.4 rad/s (its growth rate is printed), while in the FMU it is well
# damped: the water damps small, faster pitch motions more than the fitted pendulum says.
# Placing the poles for 60 degrees of modelled margin (about 0.5 rad/s) left the depth
# swinging with a period of about 17 s. The measured closed loop, not the model, is what
# the test checks.
INNER_FREQUENCY = 1.4  # rad/s
INNER_DAMPING = 0.7
DEPTH_TOLERANCE = 0.05  # m: settled depth band
HEADING_TOLERANCE_DEG = 5.0  # degrees: settled heading band

# (start time s, depth set-point m, heading set-point degrees)
PROFILE = [(0.0, 0.0, 0.0), (4.0, -0.5, 90.0), (22.0, -0.2, 90.0)]
STOP_TIME = 40.0


class Plant(hc.Plant):
    """The FMU stepped by fmpy, reading the outputs both loops need."""

    OUTPUTS = ("head.z", "head.pitch", "head.pitch_rate", "head.heading", "head.roll",
               "head.x", "head.y", "head.forward_speed")


class MovingAverage:
    """The mean of the last `window` samples: over one gait period it removes the beat
    oscillation (and its harmonics) from the depth and the pitch."""

    def __init__(self, window: int):
        self.window = max(1, int(window))
        self.history: list[float] = []

    def update(self, value: float) -> float:
        self.history.append(value)
        del self.history[:-self.window]
        return self.mean()

    def mean(self) -> float:
        return sum(self.history) / len(self.history)


class TwoPassAverage:
    """Two moving averages over one gait period in series. The pitch loop needs the second:
    with one, the loop drove a roll swing at about 0.9 Hz (below the 1.33 Hz beat, so the
    average passes about 0.4 of it) to +-44 degrees; two pass about 0.2 and the roll stays
    within 16 degrees, at the price of one more half-period of delay."""

    def __init__(self, window: int):
        self.first, self.second = MovingAverage(window), MovingAverage(window)

    def update(self, value: float) -> float:
        return self.second.update(self.first.update(value))

    def mean(self) -> float:
        return self.second.mean()


def period_mean(x: np.ndarray, window: int = PERIOD_SAMPLES) -> np.ndarray:
    """Trailing moving average over one gait period, as the controllers see the signal."""
    c = np.cumsum(np.insert(x, 0, 0.0))
    n = np.arange(1, len(x) + 1)
    lo = np.maximum(n - window, 0)
    return (c[n] - c[lo]) / (n - lo)


def step_response(fmu, name: str, value: float, t_step: float = hc.IDENT_START,
                  length: float = hc.IDENT_LENGTH, h: float = STEP):
    """Outputs of a level straight swim with input `name` stepped to `value` at t_step."""
    plant = Plant(fmu)
    rec = {k: [] for k in ("time", *Plant.OUTPUTS)}
    n = round((t_step + length) / h)
    for k in range(n + 1):
        t = k * h
        rec["time"].append(t)
        for key, v in plant.outputs().items():
            rec[key].append(v)
        if k == n:
            break
        plant.set({name: value if t >= t_step - 1e-9 else 0.0})
        plant.step(h)
    plant.close()
    return {k: np.array(v) for k, v in rec.items()}


@dataclass
class DepthModel:
    # theta(s) / K_dive(s) = b / (s^2 + a1 s + a0): the ballast rights the body (a0 > 0),
    # the water damps the pitching (a1 > 0); b < 0 since a positive K_dive dives.
    b: float  # rad/s^2 per 1/m
    a1: float  # 1/s
    a0: float  # 1/s^2
    pitch_fit_rms: float  # rad
    depth_gain: float  # G, m/s per rad of period-mean pitch
    depth_fit_rms: float  # m
    heading_change: float  # rad, period-mean heading moved by the dive step (coupling)
    roll_peak: float  # rad, largest |roll| during the dive step (coupling)

    def pitch_tf(self):
        s = control.tf("s")
        return self.b / (s * s + self.a1 * s + self.a0)


def pulse_response(fmu, name: str, value: float, start: float, width: float, length: float,
                   h: float = STEP):
    """Outputs of a level straight swim with input `name` at `value` from `start` for
    `width` seconds, then back to 0; recorded until `start + length`, with the input."""
    plant = Plant(fmu)
    rec = {k: [] for k in ("time", "input", *Plant.OUTPUTS)}
    n = round((start + length) / h)
    for k in range(n + 1):
        t = k * h
        u = value if start - 1e-9 <= t < start + width - 1e-9 else 0.0
        rec["time"].append(t)
        rec["input"].append(u)
        for key, v in plant.outputs().items():
            rec[key].append(v)
        if k == n:
            break
        plant.set({name: u})
        plant.step(h)
    plant.close()
    return {k: np.array(v) for k, v in rec.items()}


def simulated_pitch(params, t: np.ndarray, u: np.ndarray) -> np.ndarray:
    b, a1, a0 = params
    s = control.tf("s")
    response = control.forced_response(b / (s * s + a1 * s + a0), T=t, U=u)
    return np.asarray(response.outputs).ravel()


def identify_depth(fmu) -> DepthModel:
    """From a pulse of K_dive: a step alone hardly shows the pitch oscillation that the
    ballast drives (a long held dive looks like a damped response), the free swing
    after a pulse does."""
    r = pulse_response(fmu, "gait.dive_curvature", IDENT_DIVE, IDENT_START, IDENT_WIDTH,
                       IDENT_LENGTH)
    t, u, pitch = r["time"], r["input"], r["head.pitch"]
    fit = least_squares(lambda p: simulated_pitch(p, t, u) - pitch, x0=(-2.0, 0.3, 0.2))
    b, a1, a0 = fit.x
    pitch_rms = float(np.sqrt(np.mean(fit.fun ** 2)))

    # dz/dt = G theta_mean: z - z(start) = G * integral of the period-mean pitch.
    after = t >= IDENT_START - 1e-9
    theta_mean = period_mean(pitch)[after]
    z_mean = period_mean(r["head.z"])[after]
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (theta_mean[1:] + theta_mean[:-1]) * STEP)))
    dz = z_mean - z_mean[0]
    g = float(np.dot(integral, dz) / np.dot(integral, integral))
    depth_rms = float(np.sqrt(np.mean((g * integral - dz) ** 2)))
    heading = period_mean(r["head.heading"])
    return DepthModel(b=float(b), a1=float(a1), a0=float(a0), pitch_fit_rms=pitch_rms,
                      depth_gain=g, depth_fit_rms=depth_rms,
                      heading_change=float(heading[-1] - heading[after][0]),
                      roll_peak=float(np.max(np.abs(r["head.roll"][after]))))


@dataclass
class TurnCoupling:
    depth_change: float  # m, period-mean depth moved by the heading identification step
    pitch_peak: float  # rad, largest |period-mean pitch| during it


def turn_coupling(fmu) -> TurnCoupling:
    r = step_response(fmu, "gait.turn_curvature", hc.IDENT_STEP)
    after = r["time"] >= hc.IDENT_START - 1e-9
    z = period_mean(r["head.z"])
    return TurnCoupling(depth_change=float(z[-1] - z[after][0]),
                        pitch_peak=float(np.max(np.abs(period_mean(r["head.pitch"])[after]))))


@dataclass
class PitchDesign:
    """PD on the period-mean pitch and pitch rate: K_dive = kp (theta_sp - theta) - kd theta'."""
    kp: float  # 1/m per rad
    kd: float  # 1/m per rad/s
    natural_frequency: float  # rad/s, of the closed inner loop without the delay
    damping: float
    phase_margin: float  # degrees, of the linear loop with the delay model (see PITCH_NOTE)
    gain_margin_db: float
    model_growth_rate: float  # 1/s, largest real part of the modelled closed-loop poles


@dataclass
class DepthDesign:
    pitch: PitchDesign
    depth_kp: float  # rad of pitch set-point per m of depth error
    depth_crossover: float  # rad/s
    depth_phase_margin: float  # degrees, measured on the linear loop
    depth_gain_margin_db: float
    depth_overshoot: float  # percent, linear closed-loop step
    depth_settling_time: float  # s, linear closed-loop step (2 %)


def delay_tf(passes: int = 1):
    """`passes` period-mean filters and the sample-and-hold as a delay (Pade approximation)."""
    num, den = control.pade(hc.loop_delay() + (passes - 1) * 0.5 / hc.FREQUENCY, 3)
    return control.tf(num, den)


def pd_gains(model: DepthModel, w: float, zeta: float | None = None) -> tuple[float, float]:
    """kp, kd placing the delay-free inner loop's poles at s^2 + 2 zeta w s + w^2."""
    zeta = INNER_DAMPING if zeta is None else zeta
    return (w * w - model.a0) / model.b, (2 * zeta * w - model.a1) / model.b


def inner_loop(model: DepthModel, kp: float, kd: float):
    """Open pitch loop with the delay; the derivative acts on the measurement, which
    changes the set-point response but not the loop's margins."""
    s = control.tf("s")
    return (kp + kd * s) * model.pitch_tf() * delay_tf(passes=2)


def margins(loop) -> tuple[float, float, float]:
    """Phase margin (degrees), gain margin (dB) and crossover (rad/s) of an open loop."""
    gm, pm, _, wc = control.margin(loop)
    gm_db = float(20 * np.log10(gm)) if np.isfinite(gm) else math.inf
    return float(pm), gm_db, float(wc)


def design_pitch(model: DepthModel) -> PitchDesign:
    """Poles of the delay-free inner loop placed at INNER_FREQUENCY, INNER_DAMPING; its
    margins with the averaging delay are reported, not designed for (see PITCH_NOTE)."""
    kp, kd = pd_gains(model, INNER_FREQUENCY)
    loop = inner_loop(model, kp, kd)
    pm, gm_db, _ = margins(loop)
    growth = float(np.max(control.feedback(loop, 1).poles().real))
    return PitchDesign(kp=float(kp), kd=float(kd), natural_frequency=INNER_FREQUENCY,
                       damping=INNER_DAMPING, phase_margin=pm, gain_margin_db=gm_db,
                       model_growth_rate=growth)


def outer_plant(model: DepthModel, d: PitchDesign):
    """Depth per pitch set-point: the pitch loop as placed (its delay-free closed loop,
    derivative on the measurement: b kp / (s^2 + 2 zeta w s + w^2)), G/s, and the depth
    averaging delay. The modelled loop with its delay is not used here: see PITCH_NOTE."""
    s = control.tf("s")
    w, zeta = d.natural_frequency, d.damping
    inner = model.b * d.kp / (s * s + 2 * zeta * w * s + w * w)
    return inner * model.depth_gain / s * delay_tf()


def design_depth(model: DepthModel) -> DepthDesign:
    pitch = design_pitch(model)
    g = outer_plant(model, pitch)

    def phase_error(w):
        return math.degrees(np.angle(-g(1j * w))) - PHASE_MARGIN

    grid = np.logspace(-3, 1, 400)
    upper = next(w for w in grid if phase_error(w) < 0)
    wc = brentq(phase_error, grid[0], upper)
    kp = 1.0 / abs(g(1j * wc))
    loop = kp * g
    pm, gm_db, _ = margins(loop)
    info = control.step_info(control.feedback(loop, 1), T=np.linspace(0, 120, 12001))
    return DepthDesign(pitch=pitch, depth_kp=float(kp), depth_crossover=float(wc),
                       depth_phase_margin=pm, depth_gain_margin_db=gm_db,
                       depth_overshoot=float(info["Overshoot"]),
                       depth_settling_time=float(info["SettlingTime"]))


class DepthController:
    """Cascade: P on the period-mean depth gives the pitch set-point (bounded), PD on the
    period-mean pitch and pitch rate gives the dive curvature (bounded)."""

    def __init__(self, d: DepthDesign):
        self.kp, self.pd = d.depth_kp, d.pitch
        self.depth = MovingAverage(PERIOD_SAMPLES)
        self.pitch = TwoPassAverage(PERIOD_SAMPLES)
        self.pitch_rate = TwoPassAverage(PERIOD_SAMPLES)
        self.pitch_setpoint = 0.0

    def update(self, depth_setpoint: float, depth: float, pitch: float, pitch_rate: float) -> float:
        error = depth_setpoint - self.depth.update(depth)
        self.pitch_setpoint = max(-PITCH_MAX, min(PITCH_MAX, self.kp * error))
        u = (self.pd.kp * (self.pitch_setpoint - self.pitch.update(pitch))
             - self.pd.kd * self.pitch_rate.update(pitch_rate))
        return max(-DIVE_MAX, min(DIVE_MAX, u))


def setpoints_at(t: float, profile=PROFILE) -> tuple[float, float]:
    """(depth m, heading rad) in force at time t."""
    depth, heading = profile[0][1], profile[0][2]
    for start, z, deg in profile:
        if t >= start - 1e-9:
            depth, heading = z, deg
    return depth, math.radians(heading)


def closed_loop(fmu, depth_design: DepthDesign, heading_design: hc.Design, profile=PROFILE,
                stop_time: float = STOP_TIME, h: float = STEP):
    """Runs both loops; returns arrays of time, the outputs, their period means, the
    set-points and the commands."""
    plant = Plant(fmu)
    depth_ctl = DepthController(depth_design)
    heading_ctl = HeadingPI(heading_design.kp, heading_design.ti, h, PERIOD_SAMPLES, hc.U_MAX)
    keys = ("time", *Plant.OUTPUTS, "mean_depth", "mean_pitch", "mean_heading",
            "depth_setpoint", "pitch_setpoint", "heading_setpoint", "dive", "turn")
    rec = {k: [] for k in keys}
    n = round(stop_time / h)
    for k in range(n + 1):
        t = k * h
        out = plant.outputs()
        z_sp, psi_sp = setpoints_at(t, profile)
        dive = depth_ctl.update(z_sp, out["head.z"], out["head.pitch"], out["head.pitch_rate"])
        turn = heading_ctl.update(psi_sp, out["head.heading"])
        row = {"time": t, **out, "mean_depth": depth_ctl.depth.mean(),
               "mean_pitch": depth_ctl.pitch.mean(),
               "mean_heading": heading_ctl.mean_heading(), "depth_setpoint": z_sp,
               "pitch_setpoint": depth_ctl.pitch_setpoint, "heading_setpoint": psi_sp,
               "dive": dive, "turn": turn}
        for key, value in row.items():
            rec[key].append(value)
        if k == n:
            break
        plant.set({"gait.dive_curvature": dive, "gait.turn_curvature": turn})
        plant.step(h)
    plant.close()
    return {k: np.array(v) for k, v in rec.items()}


def measured_settling(rec, profile=PROFILE) -> dict[str, list[float | None]]:
    starts = [p[0] for p in profile]
    depth = [p[1] for p in profile]
    heading = [p[2] for p in profile]
    t = rec["time"]
    return {
        "depth": hc.segment_settling(t, rec["head.z"], depth, starts, DEPTH_TOLERANCE),
        "mean_depth": hc.segment_settling(t, rec["mean_depth"], depth, starts, DEPTH_TOLERANCE),
        "heading": hc.segment_settling(t, np.degrees(rec["head.heading"]), heading, starts,
                                  HEADING_TOLERANCE_DEG),
    }


def plot(rec, path: Path, profile=PROFILE, dpi: int = 110) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(13, 7.5))
    grid = fig.add_gridspec(2, 2, height_ratios=[1, 1])
    ax_z = fig.add_subplot(grid[0, 0])
    ax_psi = fig.add_subplot(grid[1, 0], sharex=ax_z)
    ax_top = fig.add_subplot(grid[0, 1])
    ax_side = fig.add_subplot(grid[1, 1], projection="3d")
    t = rec["time"]

    ax_z.plot(t, rec["head.z"], lw=0.8, color="tab:blue", label="head.z")
    ax_z.plot(t, rec["mean_depth"], lw=1.6, color="tab:orange", label="head.z, period mean (fed back)")
    ax_z.step(t, rec["depth_setpoint"], where="post", color="k", ls="--", label="depth set-point")
    ax_z.set_ylabel("depth z (m, up)")
    ax_z.set_title("Depth and heading control of EelSwimmer (cascade on gait.dive_curvature, "
                   "PI on gait.turn_curvature)", fontsize=9)
    ax_z.grid(alpha=0.3)
    ax_z.legend(loc="upper right", fontsize=8)
    ax_zb = ax_z.twinx()
    ax_zb.plot(t, np.degrees(rec["head.pitch"]), color="tab:green", lw=0.6, alpha=0.6)
    ax_zb.plot(t, np.degrees(rec["pitch_setpoint"]), color="tab:green", lw=1.2, ls=":")
    ax_zb.set_ylabel("head.pitch, pitch set-point (deg)", color="tab:green")

    ax_psi.plot(t, np.degrees(rec["head.heading"]), lw=0.8, color="tab:blue", label="head.heading")
    ax_psi.plot(t, np.degrees(rec["head.roll"]), lw=0.6, color="tab:purple", alpha=0.7,
                label="head.roll")
    ax_psi.step(t, np.degrees(rec["heading_setpoint"]), where="post", color="k", ls="--",
                label="heading set-point")
    ax_psi.set_xlabel("time (s)")
    ax_psi.set_ylabel("degrees")
    ax_psi.grid(alpha=0.3)
    ax_psi.legend(loc="center right", fontsize=8)
    ax_psib = ax_psi.twinx()
    ax_psib.plot(t, rec["turn"], color="tab:red", lw=0.8, alpha=0.7, label="gait.turn_curvature")
    ax_psib.plot(t, rec["dive"], color="tab:green", lw=0.8, alpha=0.7, label="gait.dive_curvature")
    ax_psib.set_ylabel("commands (1/m)")
    ax_psib.legend(loc="lower right", fontsize=8)

    x, y, z = rec["head.x"], rec["head.y"], rec["head.z"]
    ax_top.plot(x, y, lw=1.0, color="tab:blue")
    for start, zs, deg in profile:
        i = int(np.searchsorted(t, start - 1e-9))
        ax_top.plot(x[i], y[i], "o", color="k", ms=4)
        ax_top.annotate(f"t = {start:g} s: z = {zs:g} m, {deg:+g} deg", (x[i], y[i]),
                        textcoords="offset points", xytext=(6, 6), fontsize=8)
    ax_top.set_aspect("equal", adjustable="datalim")
    ax_top.set_xlabel("x (m)")
    ax_top.set_ylabel("y (m)")
    ax_top.set_title("Path of the nose, from above", fontsize=9)
    ax_top.grid(alpha=0.3)

    ax_side.plot(x, y, z, lw=1.0, color="tab:blue")
    ax_side.plot(x, y, np.full_like(z, min(z.min(), -0.6)), lw=0.6, color="0.7")
    ax_side.set_xlabel("x (m)")
    ax_side.set_ylabel("y (m)")
    ax_side.set_zlabel("z (m)")
    ax_side.set_title("Path of the nose in 3-D (grey: its shadow)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--out", default="out", help="directory for the PNG and the JSON summary")
    ap.add_argument("--stop-time", type=float, default=STOP_TIME)
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    depth_model = identify_depth(args.fmu)
    heading_model = hc.identify(args.fmu)
    coupling = turn_coupling(args.fmu)
    depth_design = design_depth(depth_model)
    heading_design = hc.design(heading_model)
    rec = closed_loop(args.fmu, depth_design, heading_design, PROFILE, args.stop_time)
    settle = measured_settling(rec)
    plot(rec, out / "depth_control.png")
    summary = {"depth_model": asdict(depth_model), "heading_model": asdict(heading_model),
               "turn_coupling": asdict(coupling), "depth_design": asdict(depth_design),
               "heading_design": asdict(heading_design), "profile": PROFILE,
               "settling": settle, "max_abs_dive": float(np.max(np.abs(rec["dive"]))),
               "max_abs_turn": float(np.max(np.abs(rec["turn"]))),
               "max_abs_pitch_setpoint": float(np.max(np.abs(rec["pitch_setpoint"]))),
               "max_abs_roll_deg": float(np.degrees(np.max(np.abs(rec["head.roll"])))),
               "final": {"depth": float(rec["mean_depth"][-1]),
                         "heading_deg": float(math.degrees(rec["mean_heading"][-1]))}}
    (out / "depth_control.json").write_text(json.dumps(summary, indent=2))
    m, d = depth_model, depth_design
    print(f"pitch: theta/K_dive = {m.b:.4f} / (s^2 + {m.a1:.4f} s + {m.a0:.4f}) rad/(1/m), "
          f"fit rms {math.degrees(m.pitch_fit_rms):.2f} deg; depth: dz/dt = {m.depth_gain:.4f} "
          f"theta m/s, fit rms {m.depth_fit_rms * 1000:.1f} mm")
    print(f"coupling: the dive pulse turned the heading by {math.degrees(m.heading_change):.2f} deg "
          f"and rolled the body up to {math.degrees(m.roll_peak):.1f} deg; the turn step moved "
          f"the depth by {coupling.depth_change * 1000:.1f} mm")
    print(f"heading: psi/K_turn = {heading_model.gain:.4f} / (s ({heading_model.tau:.4f} s + 1))")
    print(f"pitch PD: Kp = {d.pitch.kp:.4f} 1/m per rad, Kd = {d.pitch.kd:.4f} 1/m per rad/s "
          f"(poles w = {d.pitch.natural_frequency:.3f} rad/s, zeta = {d.pitch.damping}); with the "
          f"delay model its closed-loop growth rate is {d.pitch.model_growth_rate:+.3f} 1/s "
          f"(see PITCH_NOTE); depth P: Kp = {d.depth_kp:.4f} rad/m, crossover "
          f"{d.depth_crossover:.3f} rad/s, phase margin {d.depth_phase_margin:.1f} deg, gain margin "
          f"{d.depth_gain_margin_db:.1f} dB, linear step settling {d.depth_settling_time:.1f} s")
    print(f"heading PI: Kp = {heading_design.kp:.4f}, Ti = {heading_design.ti:.3f} s")
    for (start, z, deg), tz, tm, th in zip(PROFILE, settle["depth"], settle["mean_depth"],
                                          settle["heading"]):
        print(f"from t = {start:5.1f} s (z = {z:+.2f} m, {deg:+.0f} deg): depth within "
              f"{DEPTH_TOLERANCE * 100:g} cm after {tz} s (mean {tm} s), heading within "
              f"{HEADING_TOLERANCE_DEG:g} deg after {th} s")
    print(f"wrote {out / 'depth_control.png'}")
    return summary


if __name__ == "__main__":
    main()
