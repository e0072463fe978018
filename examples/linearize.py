"""Linearisation of EelSwimmer along one cycle of its steady straight gait, from
the FMU's exact directional derivatives (fmi2GetDirectionalDerivative, forward-mode
automatic differentiation inside the FMU) on the Model Exchange interface.

1. Steady swim: the paper's gait, integrated from the FMU's derivatives with
   scipy's DOP853 until the start-up has died out, then to a phase crossing
   (phi = 2 pi k), the start of the reference cycle.
2. A(t), B(t), C(t), D(t) at samples of that cycle, as python-control state-space
   models: the states are the FMU's 67 continuous states, the inputs its 24 gait
   inputs, the outputs those of OUTPUTS (heading, pitch, roll, yaw rate, depth,
   velocities, fluid power), every row a directional derivative of the FMU.
3. The monodromy matrix Phi(T): the variational equation dPhi/dt = A(t) Phi over one
   period, each column one directional derivative per right-hand side; its
   eigenvalues are the Floquet multipliers, sorted into stable, neutral (the
   symmetries and the integrals the dynamics does not feed back) and unstable.
4. The cycle-averaged gain from gait.turn_curvature to the heading rate: the
   linear cycle map x_{k+1} = Phi x_k + Gamma u (Gamma the period's response to a
   held input) iterated until the heading grows by the same amount every cycle;
   compared with the step-response identification of examples/heading_control.py.

    .venv/bin/python examples/linearize.py [--fmu target/fmu/EelSwimmer.fmu] [--out out] [--checks]

writes out/linearize.png (the multipliers and the heading response) and
out/linearize.json, and prints the multipliers grouped by what they mean. With
--checks (about ten minutes more) it also checks that the out-of-plane multipliers
are the model's and not the method's: their convergence with the variational
equation's tolerance and the cycle's starting phase, a nonlinear simulation from a
small perturbation along the unstable mode (Model Exchange) and from a small initial
roll or pitch (the Co-Simulation FMU), and their change with body.ballast_offset and
fluid.gravity; into out/linearize_checks.json.
"""
from __future__ import annotations

import argparse
import json
import math
from ctypes import POINTER, c_double
from pathlib import Path

import control
import numpy as np
from fmpy import read_model_description
from scipy.integrate import solve_ivp

from eelswimmer import model_exchange

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = ROOT / "target" / "fmu" / "EelSwimmer.fmu"

# s: start-up of the straight swim (60 periods). After 15 s the slowest planar
# transient (0.77 per cycle) still moved the out-of-plane multipliers by 1 % from one
# cycle to the next; from 30 s on they agree to 5e-5, and a cycle started a quarter
# period later gives them to 6 digits.
SETTLE = 45.0
SAMPLES = 16  # A(t)..D(t) samples along the cycle
RTOL, ATOL = 1e-10, 1e-12
HEADING_CONTROL_K = -0.87  # rad/s per 1/m: examples/heading_control.py's identification
OUTPUTS = ["head.heading", "head.pitch", "head.roll", "head.yaw_rate", "head.z", "head.vx",
           "head.vy", "power.fluid"]
# |mu - 1| below this: neutral (the integration's error is about 1e-8 of Phi).
NEUTRAL = 1e-6
# The state layout (crates/physics/src/dynamics.rs, module state).
POSITION, QUATERNION, VELOCITY, OMEGA, PHASE, FILTER = 0, 3, 7, 10, 13, 14
N_FILTERS = 24
RATE = FILTER + N_FILTERS
ENERGY, WATER = RATE + N_FILTERS, RATE + N_FILTERS + 2


class Exchange:
    """EelSwimmer.fmu as an FMI 2.0 model-exchange instance in continuous-time mode."""

    def __init__(self, fmu: Path, start_values: dict[str, float] | None = None):
        self.md = read_model_description(str(fmu))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.states = [d.variable.derivative.valueReference for d in self.md.derivatives]
        self.derivatives = [d.variable.valueReference for d in self.md.derivatives]
        self.inputs = [v.valueReference for v in self.md.modelVariables if v.causality == "input"]
        self.input_names = [v.name for v in self.md.modelVariables if v.causality == "input"]
        self.n = len(self.states)
        self.fmu = model_exchange(fmu, parameters=start_values, instance_name="linearize")
        self._x = np.zeros(self.n)
        self._dx = np.zeros(self.n)

    def state(self) -> np.ndarray:
        self.fmu.getContinuousStates(self._x.ctypes.data_as(control_pointer()), self.n)
        return self._x.copy()

    def set(self, t: float, x: np.ndarray):
        self.fmu.setTime(t)
        x = np.ascontiguousarray(x, dtype=float)
        self.fmu.setContinuousStates(x.ctypes.data_as(control_pointer()), self.n)

    def derivative(self, t: float, x: np.ndarray) -> np.ndarray:
        self.set(t, x)
        self.fmu.getDerivatives(self._dx.ctypes.data_as(control_pointer()), self.n)
        return self._dx.copy()

    def directional(self, unknowns, knowns, seed) -> np.ndarray:
        return np.array(self.fmu.getDirectionalDerivative(unknowns, knowns, list(seed)))

    def jacobian(self, unknowns, knowns) -> np.ndarray:
        """One directional derivative per column."""
        return np.column_stack([self.directional(unknowns, [k], [1.0]) for k in knowns])


def control_pointer():
    """The ctypes type of fmi2Real* (numpy buffers are handed to the FMU in place)."""
    return POINTER(c_double)


def heading_and_gradient(q: np.ndarray) -> tuple[float, np.ndarray]:
    """Heading = atan2 of the nose direction -R(q) e1 (any norm of q), and its gradient."""
    w, x, y, z = q
    a = -(w * w + x * x - y * y - z * z)
    b = -2.0 * (x * y + w * z)
    da = np.array([-2 * w, -2 * x, 2 * y, 2 * z])
    db = np.array([-2 * z, -2 * y, -2 * x, -2 * w])
    return math.atan2(b, a), (a * db - b * da) / (a * a + b * b)


def steady_cycle_start(m: Exchange) -> tuple[float, np.ndarray, float]:
    """Swims straight for SETTLE s, then to the next phase crossing of 2 pi k."""
    x0 = m.state()
    run = solve_ivp(m.derivative, (0.0, SETTLE), x0, method="DOP853", rtol=RTOL, atol=ATOL)
    t, x = run.t[-1], run.y[:, -1]
    # The first crossing at least a quarter cycle ahead: not one that round-off at
    # SETTLE (a whole number of periods) puts just ahead of or behind the start.
    target = 2 * math.pi * math.ceil(x[PHASE] / (2 * math.pi) + 0.25)

    def crossing(t, x):
        return x[PHASE] - target

    crossing.terminal = True
    run = solve_ivp(m.derivative, (t, t + 2.0), x, method="DOP853", rtol=RTOL, atol=ATOL,
                    events=crossing)
    frequency = x[FILTER + 4]
    return run.t_events[0][0], run.y_events[0][0], 1.0 / frequency


def state_space_along_the_cycle(m: Exchange, t0, x0, period) -> list[control.StateSpace]:
    outputs = [m.vr[n] for n in OUTPUTS]
    times = t0 + period * np.arange(SAMPLES) / SAMPLES
    run = solve_ivp(m.derivative, (t0, t0 + period), x0, method="DOP853", rtol=RTOL, atol=ATOL,
                    dense_output=True)
    models = []
    for t in times:
        x = run.sol(t)
        m.set(t, x)
        a = m.jacobian(m.derivatives, m.states)
        b = m.jacobian(m.derivatives, m.inputs)
        c = m.jacobian(outputs, m.states)
        d = m.jacobian(outputs, m.inputs)
        # python-control's signal names allow no dots.
        names = [n.replace(".", "_") for n in m.input_names]
        outputs_named = [n.replace(".", "_") for n in OUTPUTS]
        models.append(control.ss(a, b, c, d, inputs=names, outputs=outputs_named,
                                 name=f"eel_sample{len(models)}"))
    return models


def monodromy(m: Exchange, t0, x0, period, input_vr, rtol=1e-8) -> tuple[np.ndarray, np.ndarray]:
    """Phi(T) and Gamma (the period's response to a unit held input), integrated with the
    trajectory: each column of [Phi | Gamma] is one directional derivative per evaluation."""
    n = m.n

    def rhs(t, z):
        x = z[:n]
        columns = z[n:].reshape(n + 1, n).T  # n x (n + 1)
        dx = m.derivative(t, x)
        d_columns = np.empty_like(columns)
        for j in range(n):
            d_columns[:, j] = m.directional(m.derivatives, m.states, columns[:, j])
        # Gamma' = A Gamma + B e_u
        d_columns[:, n] = m.directional(m.derivatives, m.states + [input_vr],
                                        list(columns[:, n]) + [1.0])
        return np.concatenate([dx, d_columns.T.ravel()])

    z0 = np.concatenate([x0, np.eye(n).ravel(), np.zeros(n)])
    run = solve_ivp(rhs, (t0, t0 + period), z0, method="DOP853", rtol=rtol, atol=rtol * 1e-2)
    columns = run.y[n:, -1].reshape(n + 1, n).T
    return columns[:, :n], columns[:, n]


# The planar subspace of the straight swim in the horizontal plane: x, y, the
# quaternion's w and z (yaw), V0 x and y, w0 z, the phase, every filter and rate,
# both energies, the water's x and y. The rest (z, roll and pitch, their rates) is
# out of the plane; by the mirror symmetry z -> -z of the planar orbit the two
# parts decouple at first order.
PLANAR = ([POSITION, POSITION + 1, QUATERNION, QUATERNION + 3, VELOCITY, VELOCITY + 1,
           OMEGA + 2, PHASE] + list(range(FILTER, ENERGY + 2)) + [WATER, WATER + 1])


def heading_rate_per_cycle(phi, gamma, heading_row, period, cycles=12) -> np.ndarray:
    """The heading rate of each cycle after a unit step of the input (the forced linear
    cycle map from rest), in the planar subspace: the out-of-plane part of Gamma is
    zero (checked), so the out-of-plane modes, unstable ones included, stay unexcited."""
    p = np.array(PLANAR)
    phi_p, gamma_p, row = phi[np.ix_(p, p)], gamma[p], heading_row[p]
    coupling = np.max(np.abs(np.delete(gamma, p)))
    assert coupling <= 1e-9 * np.max(np.abs(gamma_p)), f"out-of-plane response {coupling}"
    x = np.zeros(len(p))
    rates = []
    for _ in range(cycles):
        before = row @ x
        x = phi_p @ x + gamma_p
        rates.append((row @ x - before) / period)
    return np.array(rates)


def state_names(m: Exchange) -> list[str]:
    by_vr = {v.valueReference: v.name for v in m.md.modelVariables}
    return [by_vr[vr] for vr in m.states]


def describe(multipliers, vectors, names) -> list[dict]:
    """Each multiplier with its plane (the share of its eigenvector in PLANAR) and the
    states that dominate the eigenvector."""
    rows = []
    for mu, v in zip(multipliers, vectors.T):
        weight = np.abs(v) / np.linalg.norm(v)
        planar = float(np.sum(weight[PLANAR] ** 2))
        top = [names[i] for i in np.argsort(-weight)[:3]]
        rows.append({"mu": mu, "planar": planar, "top": top})
    return rows


# The neutral directions: the dynamics is invariant under a translation (x, y, z), a
# rotation about the vertical (gravity's direction: the heading) and a shift along
# the orbit (the phase), reads the quaternion's direction only (its norm is kept),
# and does not feed back its integrals (E_f, E_act, the water displacement's three
# components).
NEUTRAL_EXPECTED = {"translation x, y, z": 3, "heading (rotation about e3)": 1,
                    "phase (shift along the orbit)": 1, "quaternion norm": 1,
                    "energies E_f, E_act": 2, "water displacement": 3}


def classify(rows) -> dict[str, list]:
    """Unstable, neutral and stable multipliers."""
    return {
        "unstable": [r for r in rows if abs(r["mu"]) > 1 + NEUTRAL],
        "neutral": [r for r in rows if abs(r["mu"] - 1) <= NEUTRAL],
        "stable": [r for r in rows if abs(r["mu"]) < 1 - NEUTRAL],
    }


def plane(r) -> str:
    return "in-plane" if r["planar"] > 0.5 else "out-of-plane"


def floquet(m: Exchange, t0, x0, period, rtol=1e-8):
    """Phi, Gamma and the multipliers (largest first) with their eigenvectors."""
    phi, gamma = monodromy(m, t0, x0, period, m.vr["gait.turn_curvature"], rtol=rtol)
    multipliers, vectors = np.linalg.eig(phi)
    order = np.argsort(-np.abs(multipliers))
    return phi, gamma, multipliers[order], vectors[:, order]


def print_multipliers(rows):
    print("Floquet multipliers (plane: share of the eigenvector in the horizontal plane):")
    for r in rows:
        mu = r["mu"]
        print(f"  {mu.real:+.6f} {mu.imag:+.6f}i  |mu| = {abs(mu):.6f}  {plane(r):12s}  "
              f"{', '.join(r['top'])}")
    kinds = classify(rows)
    print(f"unstable ({len(kinds['unstable'])}): " + ", ".join(
        f"{abs(r['mu']):.4f} {plane(r)}" for r in kinds["unstable"]))
    print(f"neutral ({len(kinds['neutral'])}, |mu - 1| <= {NEUTRAL:g}; expected "
          f"{sum(NEUTRAL_EXPECTED.values())}: " + ", ".join(
              f"{k} {n}" for k, n in NEUTRAL_EXPECTED.items()) + ")")
    filters = [r for r in kinds["stable"] if abs(r["mu"]) < 1e-2]
    others = [r for r in kinds["stable"] if abs(r["mu"]) >= 1e-2]
    print(f"stable ({len(kinds['stable'])}): {len(filters)} of the gait filters "
          f"(|mu| about {np.median([abs(r['mu']) for r in filters]):.2e}), and "
          + ", ".join(f"{abs(r['mu']):.4f} {plane(r)}" for r in others))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", type=Path, default=DEFAULT_FMU)
    parser.add_argument("--out", type=Path, default=ROOT / "out")
    parser.add_argument("--checks", action="store_true",
                        help="check the unstable multipliers (about ten minutes more)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)

    m = Exchange(args.fmu)
    t0, x0, period = steady_cycle_start(m)
    m.set(t0, x0)
    heading_vr = m.vr["head.heading"]
    heading_row = m.jacobian([heading_vr], m.states)[0]
    heading0, grad = heading_and_gradient(x0[QUATERNION:QUATERNION + 4])
    reported = m.fmu.getReal([heading_vr])[0]
    assert abs(math.remainder(heading0 - reported, 2 * math.pi)) < 1e-12, (heading0, reported)
    # The FMU's derivative of head.heading against the quaternion's, by hand.
    assert np.allclose(heading_row[QUATERNION:QUATERNION + 4], grad, rtol=1e-12, atol=1e-14)
    print(f"steady straight swim: cycle from t = {t0:.4f} s, period T = {period:.6f} s")

    models = state_space_along_the_cycle(m, t0, x0, period)
    print(f"A(t), B(t), C(t), D(t): {len(models)} python-control models along the cycle, "
          f"{models[0].nstates} states, {models[0].ninputs} inputs, {models[0].noutputs} outputs")

    phi, gamma, multipliers, vectors = floquet(m, t0, x0, period)
    np.savez(args.out / "linearize.npz", phi=phi, gamma=gamma, x0=x0, period=period)
    rows = describe(multipliers, vectors, state_names(m))
    print_multipliers(rows)
    rates = heading_rate_per_cycle(phi, gamma, heading_row, period)
    # The window of heading_control.py's identification: 6 s after the step, here from
    # the 3rd cycle on (the first two carry the filter's and the body's transient).
    window = rates[2:int(round(6.0 / period))]
    gain = float(np.mean(window))
    print("heading rate per cycle after a unit step of gait.turn_curvature, rad/s per 1/m:")
    print("  " + " ".join(f"{r:.4f}" for r in rates))
    print(f"cycle-averaged gain turn_curvature -> heading rate (cycles 3 to {2 + len(window)}): "
          f"{gain:.4f} rad/s per 1/m (heading_control.py's step identification: about "
          f"{HEADING_CONTROL_K})")
    kinds = classify(rows)
    (args.out / "linearize.json").write_text(json.dumps({
        "period": period,
        "multipliers": [{"re": r["mu"].real, "im": r["mu"].imag, "planar_share": r["planar"],
                         "dominant_states": r["top"]} for r in rows],
        "counts": {k: len(v) for k, v in kinds.items()},
        "heading_rate_per_cycle": list(rates),
        "heading_rate_gain": gain,
    }, indent=2))
    plot(args.out / "linearize.png", rows, phi, gamma, heading_row, period)
    if args.checks:
        checks = check_instability(m, args.fmu, t0, x0, period, multipliers, vectors)
        (args.out / "linearize_checks.json").write_text(json.dumps(checks, indent=2))
    m.fmu.terminate()
    m.fmu.freeInstance()


def top_multipliers(multipliers, n=3) -> list[str]:
    return [f"{mu.real:+.6f}{mu.imag:+.6f}i" for mu in multipliers[:n]]


def check_instability(m: Exchange, fmu: Path, t0, x0, period, multipliers, vectors) -> dict:
    """Whether the unstable multipliers are the model's: each check prints and returns
    the largest multipliers (or growth factors per cycle)."""
    checks = {"reference": top_multipliers(multipliers)}
    print("checks of the unstable multipliers:")
    for rtol in [1e-6, 1e-10]:
        mus = floquet(m, t0, x0, period, rtol=rtol)[2]
        checks[f"variational rtol {rtol:g}"] = top_multipliers(mus)
    run = solve_ivp(m.derivative, (t0, t0 + period / 4), x0, method="DOP853", rtol=RTOL,
                    atol=ATOL)
    mus = floquet(m, run.t[-1], run.y[:, -1], period)[2]
    checks["cycle started a quarter period later"] = top_multipliers(mus)
    checks["nonlinear ME, growth per cycle along the unstable mode"] = nonlinear_growth(
        m, t0, x0, period, np.real(vectors[:, 0]))
    checks.update(co_simulation_growth(fmu, period))
    for start in [{"body.ballast_offset": 0.0}, {"body.ballast_offset": 0.02},
                  {"body.ballast_offset": 0.05}, {"fluid.gravity": 0.0}]:
        other = Exchange(fmu, start)
        t1, x1, p1 = steady_cycle_start(other)
        checks[", ".join(f"{k} = {v}" for k, v in start.items())] = top_multipliers(
            floquet(other, t1, x1, p1)[2])
        other.fmu.terminate()
        other.fmu.freeInstance()
    for name, value in checks.items():
        print(f"  {name}: {value}")
    return checks


def nonlinear_growth(m: Exchange, t0, x0, period, mode, eps=1e-7, cycles=5) -> list[str]:
    """The perturbation's projection on `mode` after each cycle, over the previous one,
    from the nonlinear equations (two runs: the orbit and the perturbed one)."""
    mode = mode / np.max(np.abs(mode))
    times = t0 + period * np.arange(cycles + 1)
    runs = [solve_ivp(m.derivative, (t0, times[-1]), x, method="DOP853", rtol=1e-11,
                      atol=1e-13, t_eval=times) for x in (x0, x0 + eps * mode)]
    projection = mode @ (runs[1].y - runs[0].y) / (mode @ mode)
    return [f"{projection[k + 1] / projection[k]:.4f}" for k in range(cycles)]


def co_simulation_growth(fmu: Path, period, stop=18.0) -> dict:
    """The Co-Simulation FMU from rest with an initial roll (or pitch) of 1e-9 rad: the
    growth per cycle of the largest |roll| (|pitch|), cycles 16 to 20 (after the
    start-up, before the perturbation is large)."""
    from fmpy import simulate_fmu

    growth = {}
    for start, name in [("initial.roll", "head.roll"), ("initial.pitch", "head.pitch")]:
        r = simulate_fmu(str(fmu), fmi_type="CoSimulation", stop_time=stop, output_interval=0.01,
                         start_values={start: 1e-9}, output=[name])
        t = r["time"]
        peaks = [np.max(np.abs(r[name][(t >= k * period) & (t < (k + 1) * period)]))
                 for k in range(int(stop / period))]
        growth[f"co-simulation, {start} = 1e-9: growth of |{name}| per cycle, cycles 16-20"] = [
            f"{peaks[k + 1] / peaks[k]:.4f}" for k in range(15, 20)]
    return growth


def plot(path: Path, rows, phi, gamma, heading_row, period):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.5))
    circle = np.linspace(0, 2 * np.pi, 400)
    left.plot(np.cos(circle), np.sin(circle), color="0.7", lw=1)
    for planar, colour, label in [(True, "C0", "in the plane"), (False, "C3", "out of the plane")]:
        mus = np.array([r["mu"] for r in rows if (r["planar"] > 0.5) == planar])
        left.scatter(mus.real, mus.imag, s=18, color=colour, label=label)
    left.legend(loc="lower left", fontsize=8)
    left.set_aspect("equal")
    left.set_xlabel("Re mu")
    left.set_ylabel("Im mu")
    left.set_title("Floquet multipliers of the straight swim")
    p = np.array(PLANAR)
    x = np.zeros(len(p))
    headings = [0.0]
    for _ in range(30):
        x = phi[np.ix_(p, p)] @ x + gamma[p]
        headings.append(heading_row[p] @ x)
    right.plot(np.arange(len(headings)) * period, headings, "o-", ms=3)
    right.set_xlabel("time after the step, s")
    right.set_ylabel("heading per unit turn curvature, rad per 1/m")
    right.set_title("Linear response to a held turn curvature (per cycle)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
