"""The speed-efficiency trade-off of EelSwimmer's gaits: NSGA-II (pymoo) fronts of
mean speed (L/s) against eta_f for gait law 1 and gait law 4, every population's
FMU runs submitted to Dask.

    .venv/bin/python examples/pareto.py                    # LocalCluster, 2 workers
    .venv/bin/python examples/pareto.py --scheduler tcp://host:8786   # existing cluster
    .venv/bin/python examples/pareto.py --quick            # a short run

Both objectives are maximised: the mean speed v_bar / L (body lengths per second)
and eta_f = F_r(v_bar) v_bar / P_bar, read from the FMU's `cycle.mean_speed` and
`cycle.efficiency` (the last completed gait cycle) once the gait is stabilised.

**One evaluation mirrors `eel optimize`** (crates/design/src/evaluate.rs `simulate`,
crates/physics/src/stable.rs `swim_until_stable`, and the defaults of
`EvaluationSettings` and of `eel optimize --cells/--rel-tol`): a fresh instance with
`solver.cells` = 100 and `solver.rel_tol` = 1e-6 starts straight at
`initial.speed` = 0.6 m/s, is advanced half a period at a time, and each time
`cycle.count` grows the last cycle's mean speed v is compared with the previous
cycle's: stabilised when v > 0, |v - v_prev| <= 1e-3 v and at least 3 cycles are
complete; given up ("not_converged") at 60 cycles. Speed in L/s is
`cycle.mean_speed / body.length`, as `GaitMetrics::speed_body_lengths`.
`examples/optimize_fmpy.py` runs the same loop; its test holds it to the Rust
evaluation to 1e-12.

**Infeasible designs are a constraint, not a penalty**: a run the FMU refuses or
cannot integrate ("failed"), a gait still changing after 60 cycles
("not_converged"), and a run that left the envelope where the model's results are
trustworthy at any communication point ("outside_envelope": the FMU's doStep answered
fmi2Warning, docs/limits.md: too few cells per wavelength, a folded or coiled body, or
a cycle faster than 2 L/s, above the model's calibration; `eel optimize` applies no
such constraint, and its optimum is inside) get the constraint value g = 1
(feasible: g = -1). NSGA-II's
constrained domination ranks every such design below every feasible one, the same
rule as `Cost::merit` returning None in `eel optimize`; their objectives are never
used and they never appear in a front.

**Law 1**: the paper's design variables D = (A, alpha, lambda, T) in the bounds of
its table 1 (A 0.05..0.12 m, alpha 2.5..3.5, lambda 0.5..1.5 m, T 0.5..1.0 s).

**Law 4** (`gait.law = 4`, docs/model.md): the body's curvature is the not-a-knot
spline through the eight control-point curvatures `gait.curvature[i]` at
X_i = (i - 1) L / 7, which the master sets at every communication point. The design
variables are the eight curvature amplitudes a_1..a_8 (1/m) and the frequency f (Hz)
of the travelling wave

    kappa_i(t) = a_i sin(2 pi (f t - X_i / lambda_4)),   lambda_4 = L = 1 m,

with bounds a_i in [0, 8] 1/m and f in [1, 2] Hz. Why these: f covers the same
periods as law 1's T (0.5..1.0 s); one wavelength per body length is what
examples/cpg.py drives, and seven control-point intervals resolve one wavelength
well (two waves would leave 3.5 points per wave for the spline); 8 1/m is the top of
cpg.py's range (2 to 8 1/m from head to tail) and above the tail curvature of every
law-1 gait of table 1's box at lambda = 1 m (A (alpha^2 + k^2) <= 0.12 (3.5^2 +
(2 pi)^2) = 6.2 1/m). The phase lag is fixed, so law 4 searches the amplitude
profile along the body, not the wavelength. The FMU filters every input (critically
damped, `gait.time_constant` tau = 0.1 s) and holds it over each communication step
(T / 20 here): the commanded values are pre-compensated (amplitude times
1 + (omega tau)^2, phase advanced by 2 atan(omega tau) and by half a step), so the
body's curvature at the control points is the wave above, not an attenuated and
delayed one. The stabilisation rule is law 1's, checked at the same half periods.

**Seeding, honestly**: each initial population holds the paper's initial gait (table
1: A = 0.08 m, alpha = 3, lambda = 1 m, T = 0.75 s; for law 4 its small-amplitude
curvature a_i = A e^{alpha (X_i/L - 1)} (alpha^2 + (2 pi / lambda)^2) at
f = 1 / 0.75 Hz), the gait `eel optimize` starts from too; the rest is Latin
hypercube sampling. Nothing is seeded from `eel optimize`'s answer and no front is
polished: the efficient end comes from the generations alone. The one tuning is
the SBX/mutation distribution index, 2 instead of pymoo's 15/20 (wider steps), because
law 1's front is broken in two (see `RunConfig`); with it, 30 generations of 40
(`SHORT`) bring law 1's most efficient design within 1 % of `eel optimize`'s eta_f
for every seed tried (1 to 8), which tests/python/test_pareto.py checks against a
live `eel optimize` run.

**Deterministic** for a given seed: pymoo draws every random number in this process,
each evaluation is a pure function of its design (a fresh FMU instance), results are
gathered in population order, and identical designs (by bit pattern) are evaluated
once, so neither the worker count nor which worker runs what changes a bit.

Writes into --out: pareto_law1.csv, pareto_law4.csv (the non-dominated designs, their
design variables and both objectives, by increasing speed) and pareto.png (both
fronts in the speed-eta plane with the paper's two table-1 gaits as they swim in this
model and `eel optimize`'s optimum, from running `--eel` with its defaults).
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import os
import subprocess
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = Path(os.environ.get("EELSWIMMER_FMU", ROOT / "target" / "fmu" / "EelSwimmer.fmu"))
DEFAULT_EEL = ROOT / "target" / "release" / "eel"


@dataclass(frozen=True)
class Settings:
    """The defaults of the Rust `EvaluationSettings` and of `eel optimize`."""
    cells: int = 100
    rel_tol: float = 1e-6
    warm_start_speed: float = 0.6  # m/s, initial.speed
    tolerance: float = 1e-3  # relative change of the cycle mean speed
    min_cycles: int = 3
    max_cycles: int = 60
    law4_steps_per_period: int = 20  # communication steps per period under law 4


@dataclass(frozen=True)
class Law:
    """A gait law's design space: variable names (CSV columns, with units) and bounds."""
    number: int
    names: tuple[str, ...]
    lower: tuple[float, ...]
    upper: tuple[float, ...]
    initial: tuple[float, ...]  # the paper's initial gait in this law's variables


PAPER_INITIAL = (0.08, 3.0, 1.0, 0.75)  # table 1: A (m), alpha, lambda (m), T (s)
PAPER_OPTIMISED = (0.06, 3.4, 0.52, 0.65)  # table 1's optimised values
LAW4_WAVELENGTH = 1.0  # m, lambda_4: one wave per body length (body.length = 1 m)
LAW4_POINTS = 8
LAW4_MAX_CURVATURE = 8.0  # 1/m


def law1_curvature_amplitudes(design, length: float = 1.0) -> tuple[float, ...]:
    """The small-amplitude curvature y'' of law 1's y = A e^{alpha (X/L - 1)}
    sin(2 pi (X/lambda - t/T)) at the eight control points, 1/m: its amplitude is
    A e^{alpha (X/L - 1)} ((alpha/L)^2 + k^2), k = 2 pi / lambda (the two quadrature
    terms (alpha^2/L^2 - k^2) and 2 alpha k / L add up to that exactly)."""
    amplitude, alpha, wavelength, _ = design
    k = 2.0 * math.pi / wavelength
    xs = [i * length / (LAW4_POINTS - 1) for i in range(LAW4_POINTS)]
    return tuple(amplitude * math.exp(alpha * (x / length - 1.0)) * ((alpha / length) ** 2 + k * k)
                 for x in xs)


LAW1 = Law(1, ("amplitude_m", "alpha", "wavelength_m", "period_s"),
           (0.05, 2.5, 0.5, 0.5), (0.12, 3.5, 1.5, 1.0), PAPER_INITIAL)
LAW4 = Law(4, tuple(f"curvature_{i}_per_m" for i in range(1, LAW4_POINTS + 1)) + ("frequency_hz",),
           (0.0,) * LAW4_POINTS + (1.0,), (LAW4_MAX_CURVATURE,) * LAW4_POINTS + (2.0,),
           law1_curvature_amplitudes(PAPER_INITIAL) + (1.0 / PAPER_INITIAL[3],))
LAWS = {1: LAW1, 4: LAW4}
OBJECTIVES = ("speed_body_lengths_per_s", "efficiency")


@dataclass(frozen=True)
class Evaluation:
    law: int
    design: tuple[float, ...]
    # "converged", "not_converged" or "failed" (as the Rust `Status`), or
    # "outside_envelope": converged, but the run left the envelope on the way.
    status: str
    cycles: int = 0
    speed: float = math.nan  # v_bar / L, 1/s (L/s)
    efficiency: float = math.nan  # eta_f
    message: str = ""
    seconds: float = field(default=0.0, compare=False)  # the run's own wall time, s

    @property
    def feasible(self) -> bool:
        return self.status == "converged"


# ---------------------------------------------------------------------------------
# One FMU run (executed on a Dask worker)

FMI2_WARNING = 1  # fmi2Status
FMI2_TRUE = 1  # noSetFMUStatePriorToCurrentPoint, as fmpy's doStep passes it

_EXTRACTED: dict[str, tuple[str, object]] = {}


def _unzipped_fmu(fmu_bytes: bytes):
    """The FMU extracted and its model description read once per worker process
    (keyed by content), so a remote cluster needs no shared file system."""
    key = hashlib.sha256(fmu_bytes).hexdigest()
    if key not in _EXTRACTED:
        from fmpy import read_model_description

        from eelswimmer import unzipped_bytes

        folder = unzipped_bytes(fmu_bytes)
        _EXTRACTED[key] = (folder, read_model_description(str(Path(folder) / "modelDescription.xml")))
    return _EXTRACTED[key]


def evaluate(law: int, design: tuple[float, ...], fmu_bytes: bytes,
             settings: Settings = Settings()) -> Evaluation:
    """Simulates one design until its cycle averages are stabilised (the rule of
    `Swimmer::swim_until_stable`), from a fresh instance: a pure function of its
    arguments (but for `seconds`, which equality ignores). Any FMU error makes the
    design "failed"."""
    started = time.perf_counter()
    result = _evaluate(law, tuple(float(x) for x in design), fmu_bytes, settings)
    return replace(result, seconds=time.perf_counter() - started)


def _evaluate(law, design, fmu_bytes, settings) -> Evaluation:
    from fmpy.fmi2 import FMU2Slave

    unzip_dir, md = _unzipped_fmu(fmu_bytes)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip_dir,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="pareto")
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.setInteger([vr["gait.law"], vr["solver.cells"]], [law, settings.cells])
        fmu.setReal([vr["solver.rel_tol"], vr["initial.speed"]],
                    [settings.rel_tol, settings.warm_start_speed])
        # Before initialisation, as start values: alpha, lambda and f's filters start
        # at their inputs (docs/model.md), as the Rust Swimmer::new(params, inputs).
        constant = _law1_inputs(design, vr) if law == 1 else _law4_constant_inputs(design, vr)
        fmu.setReal(list(constant), list(constant.values()))
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        drive = _law1_drive(design) if law == 1 else _law4_drive(design, vr, fmu, settings)
        length = fmu.getReal([vr["body.length"]])[0]
        return _swim_until_stable(fmu, vr, law, design, drive, length, settings)
    except Exception as e:  # fmpy raises on fmi2Error/fmi2Discard: the design failed
        return Evaluation(law, design, "failed", message=str(e))
    finally:
        try:
            fmu.terminate()
        except Exception:
            pass
        fmu.freeInstance()


@dataclass
class _Drive:
    """How the master advances one half period: the period (s), and the inputs to set
    before each of the half period's communication steps (None: constant inputs)."""
    period: float
    steps_per_half_period: int
    set_inputs: object = None  # callable(t) or None


def _law1_inputs(design, vr) -> dict:
    amplitude, alpha, wavelength, period = design
    if not (period > 0.0 and math.isfinite(period)):
        raise ValueError(f"period = {period}: must be finite and > 0")  # as evaluate.rs
    return {vr["gait.amplitude"]: amplitude, vr["gait.alpha"]: alpha,
            vr["gait.wavelength"]: wavelength, vr["gait.frequency"]: 1.0 / period}


def _law1_drive(design) -> _Drive:
    # The period enters as f = 1/T and is recovered as 1/f, as Design::gait_inputs and
    # swim_until_stable do, so the half periods are the same floating-point numbers.
    return _Drive(1.0 / (1.0 / design[3]), 1)


def _law4_constant_inputs(design, vr) -> dict:
    frequency = design[-1]
    if not (frequency > 0.0 and math.isfinite(frequency)):
        raise ValueError(f"frequency = {frequency}: must be finite and > 0")
    return {vr["gait.frequency"]: frequency}


def _law4_drive(design, vr, fmu, settings: Settings) -> _Drive:
    """The travelling curvature wave at the control points, pre-compensated for the
    FMU's input filter 1 / (1 + tau s)^2 and for holding each value over a step h:
    commanding a (1 + (w tau)^2) sin(w (t + h/2) + 2 atan(w tau) - k X_i) over
    [t, t + h] makes the filtered curvature a sin(w t - k X_i) (to the hold's ripple
    near the step frequency, which the filter attenuates by (w_h tau)^2 ~ 1e-3)."""
    *amplitudes, frequency = design
    period = 1.0 / frequency
    steps = settings.law4_steps_per_period // 2
    h = 0.5 * period / steps
    tau = fmu.getReal([vr["gait.time_constant"]])[0]
    w = 2.0 * math.pi * frequency
    gain = 1.0 + (w * tau) ** 2
    lead = 2.0 * math.atan(w * tau) + 0.5 * w * h
    k = 2.0 * math.pi / LAW4_WAVELENGTH
    xs = np.arange(LAW4_POINTS) / (LAW4_POINTS - 1)  # X_i / L, body.length = 1 m
    a = gain * np.asarray(amplitudes)
    curvature_vrs = [vr[f"gait.curvature[{i}]"] for i in range(1, LAW4_POINTS + 1)]

    def set_inputs(t):
        fmu.setReal(curvature_vrs, list(a * np.sin(w * t + lead - k * xs)))

    return _Drive(period, steps, set_inputs)


def _swim_until_stable(fmu, vr, law, design, drive: _Drive, length: float,
                       settings: Settings) -> Evaluation:
    """Half a period per stage until a cycle closes (never two in one stage), then the
    0.1 % test on consecutive cycles' mean speed, exactly as `swim_until_stable`."""
    half_period = 0.5 * drive.period  # 0.5 / f in stable.rs: the same number
    h = half_period / drive.steps_per_half_period
    count_vr = vr["cycle.count"]
    metric_vrs = [vr["cycle.mean_speed"], vr["cycle.efficiency"]]
    t, seen, previous, left_envelope = 0.0, 0, None, False
    while True:
        start = t
        for j in range(drive.steps_per_half_period):
            now = start + j * h
            if drive.set_inputs is not None:
                drive.set_inputs(now)
            size = (start + half_period - now) if j == drive.steps_per_half_period - 1 else h
            # fmpy's doStep drops the status: call fmi2DoStep itself, which fmpy
            # raises from from fmi2Error on. fmi2Warning: the step left the envelope
            # (docs/limits.md).
            status = fmu.fmi2DoStep(fmu.component, now, size, FMI2_TRUE)
            left_envelope = left_envelope or status == FMI2_WARNING
        t = start + half_period  # the same sum of half periods as Swimmer::advance_by
        cycles = fmu.getInteger([count_vr])[0]
        if cycles == seen:
            continue
        seen = cycles
        speed, eta = fmu.getReal(metric_vrs)
        change = math.inf if previous is None else abs((speed - previous) / speed)
        previous = speed
        stable = speed > 0.0 and change <= settings.tolerance and cycles >= settings.min_cycles
        if stable or cycles >= settings.max_cycles:
            status = "converged" if stable else "not_converged"
            if left_envelope:
                status = "outside_envelope"
            return Evaluation(law, design, status, cycles, speed / length, eta)


# ---------------------------------------------------------------------------------
# Batches on Dask, with the cache of distinct designs

class DaskEvaluator:
    """Evaluates batches of designs as Dask tasks, each distinct design (bit pattern)
    once; results come back in the batch's order whatever worker ran them."""

    def __init__(self, client, fmu_bytes: bytes, settings: Settings = Settings()):
        self.client = client
        self.settings = settings
        self.fmu = client.scatter(fmu_bytes, broadcast=True)
        self.cache: dict[tuple, Evaluation] = {}
        self.evaluation_seconds = 0.0  # wall time spent waiting for batches, s
        self.batch_task_seconds: list[list[float]] = []  # each batch's runs' own times, s

    def batch(self, law: int, designs) -> list[Evaluation]:
        keys = [(law,) + tuple(float(x) for x in d) for d in designs]
        fresh = list(dict.fromkeys(k for k in keys if k not in self.cache))
        if fresh:
            started = time.perf_counter()
            futures = self.client.map(evaluate, [k[0] for k in fresh], [k[1:] for k in fresh],
                                      fmu_bytes=self.fmu, settings=self.settings, pure=False)
            for key, result in zip(fresh, self.client.gather(futures)):
                self.cache[key] = result
            self.evaluation_seconds += time.perf_counter() - started
            self.batch_task_seconds.append([self.cache[k].seconds for k in fresh])
        return [self.cache[k] for k in keys]

    def evaluations(self, law: int | None = None) -> int:
        return sum(1 for k in self.cache if law is None or k[0] == law)


def local_client(workers: int):
    """A LocalCluster of single-threaded worker processes (fmpy runs are CPU-bound)."""
    from dask.distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=None)
    return Client(cluster)


# ---------------------------------------------------------------------------------
# NSGA-II

@dataclass(frozen=True)
class RunConfig:
    population: int = 40
    generations: int = 60
    seed: int = 1
    # SBX and polynomial-mutation distribution index. pymoo's defaults (15 and 20)
    # make children close to their parents, and law 1's front is broken: at
    # A, alpha, lambda on their lower bounds, T = 0.5 s (0.70 L/s, eta_f 0.666)
    # dominates T = 0.55..0.75 s, so the efficient branch (T near 0.9 s, eta_f 0.72)
    # lies across a gap. With 15, 2 seeds in 8 stayed on the T = 0.5 s branch
    # (eta_f 0.667, -7.6 %) even after 60 generations of 40; with 2 (wider steps),
    # all 8 seeds reached within 0.33 % of eel optimize's eta_f in 30 generations.
    distribution_index: float = 2.0


def _problem(law: Law, evaluator: DaskEvaluator):
    from pymoo.core.problem import Problem

    class GaitProblem(Problem):
        """Minimises (-speed, -eta_f) subject to g <= 0 (g = 1: failed or unconverged)."""

        def __init__(self):
            super().__init__(n_var=len(law.names), n_obj=2, n_ieq_constr=1,
                             xl=np.array(law.lower), xu=np.array(law.upper))

        def _evaluate(self, x, out, *args, **kwargs):
            results = evaluator.batch(law.number, x)
            out["F"] = np.array([[-r.speed, -r.efficiency] if r.feasible else [0.0, 0.0]
                                 for r in results])
            out["G"] = np.array([[-1.0] if r.feasible else [1.0] for r in results])

    return GaitProblem()


def initial_population(law: Law, size: int, seed: int) -> np.ndarray:
    """The paper's initial gait first, then a Latin hypercube over the bounds."""
    from pymoo.operators.sampling.lhs import LHS
    from pymoo.core.problem import Problem

    box = Problem(n_var=len(law.names), xl=np.array(law.lower), xu=np.array(law.upper))
    rest = LHS().do(box, size - 1, random_state=np.random.default_rng(seed)).get("X")
    return np.vstack([np.array(law.initial), rest])


def nsga2_front(law: Law, evaluator: DaskEvaluator, config: RunConfig) -> list[Evaluation]:
    """The non-dominated feasible designs of an NSGA-II run, by increasing speed."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize

    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM

    algorithm = NSGA2(pop_size=config.population,
                      sampling=initial_population(law, config.population, config.seed),
                      crossover=SBX(prob=0.9, eta=config.distribution_index),
                      mutation=PM(eta=config.distribution_index))
    result = minimize(_problem(law, evaluator), algorithm, ("n_gen", config.generations),
                      seed=config.seed, verbose=False)
    # The final population's first front (pymoo's result.opt), looked up in the cache
    # so every number reported is the FMU's own.
    if result.X is None:
        return []
    designs = np.atleast_2d(result.X)
    front = [e for e in evaluator.batch(law.number, designs) if e.feasible]
    return sorted(non_dominated(front), key=lambda e: (e.speed, -e.efficiency))


def dominates(a: Evaluation, b: Evaluation) -> bool:
    """a at least as fast and as efficient as b, and better in one."""
    return (a.speed >= b.speed and a.efficiency >= b.efficiency
            and (a.speed > b.speed or a.efficiency > b.efficiency))


def non_dominated(evaluations: list[Evaluation]) -> list[Evaluation]:
    unique = list({(e.speed, e.efficiency): e for e in evaluations}.values())
    return [e for e in unique if not any(dominates(o, e) for o in unique)]


# ---------------------------------------------------------------------------------
# eel optimize, CSV and the picture

def eel_optimum(eel: str | os.PathLike, out: Path, extra_args=()) -> dict:
    """`eel optimize` with its defaults (plus `extra_args`); the `optimised` entry of
    its result.json (design, efficiency, speed_body_lengths, status)."""
    out.mkdir(parents=True, exist_ok=True)
    subprocess.run([str(eel), "optimize", "--out", str(out), *extra_args], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return json.loads((out / "result.json").read_text())["optimised"]


def write_front(front: list[Evaluation], law: Law, path: Path) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(law.names + OBJECTIVES)
        for e in front:
            w.writerow([repr(x) for x in e.design] + [repr(e.speed), repr(e.efficiency)])


def read_front(path: Path) -> tuple[list[str], np.ndarray]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def plot(fronts: dict[int, list[Evaluation]], paper: dict[str, Evaluation], eel: dict | None,
         path: Path, dpi: int = 120) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 5.2))
    styles = {1: ("C0", "o", "law 1: A, alpha, lambda, T (table 1's box)"),
              4: ("C1", "s", "law 4: 8 control-point curvatures, f")}
    for number, front in fronts.items():
        colour, marker, label = styles[number]
        ax.plot([e.speed for e in front], [e.efficiency for e in front], marker=marker,
                color=colour, ms=4, lw=1, label=f"NSGA-II front, {label}")
    for (name, e), marker in zip(paper.items(), ("^", "v")):
        if e.feasible:
            ax.plot(e.speed, e.efficiency, marker, color="k", ms=8, mfc="none",
                    label=f"paper's {name} gait (table 1) in this model")
    if eel is not None:
        ax.plot(eel["speed_body_lengths"], eel["efficiency"], "*", color="C3", ms=14,
                label="eel optimize's optimum (eta_f)")
    ax.set_xlabel("mean speed (body lengths per second)")
    ax.set_ylabel("efficiency eta_f")
    ax.set_title("Speed-efficiency trade-off (stabilised cycle means)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Software": None})
    plt.close(fig)


# ---------------------------------------------------------------------------------

QUICK = RunConfig(population=16, generations=8)
# The cheapest configuration measured to bring law 1's efficient end within 1 % of
# eel optimize's eta_f for each of seeds 1 to 8 (worst -0.33 %): tests/python/test_pareto.py.
SHORT = RunConfig(population=40, generations=30)


@dataclass
class Outcome:
    fronts: dict[int, list[Evaluation]]
    paper: dict[str, Evaluation]
    eel: dict | None
    evaluations: dict[int, int]
    seconds: float  # wall time of the NSGA-II runs (without the cluster's start-up)
    evaluator: DaskEvaluator | None = None
    batches: int = 0  # the evaluator's batches made by NSGA-II (one per generation and law)


def run(client, fmu_bytes: bytes, config: RunConfig, laws=(1, 4), settings: Settings = Settings(),
        ) -> Outcome:
    """The fronts of `laws` and the paper's gaits, evaluated on `client`."""
    evaluator = DaskEvaluator(client, fmu_bytes, settings)
    started = time.perf_counter()
    fronts = {n: nsga2_front(LAWS[n], evaluator, config) for n in laws}
    seconds = time.perf_counter() - started
    evaluations = {n: evaluator.evaluations(n) for n in laws}  # NSGA-II's alone
    batches = len(evaluator.batch_task_seconds)
    paper = dict(zip(("initial", "optimised"), evaluator.batch(1, [PAPER_INITIAL, PAPER_OPTIMISED])))
    return Outcome(fronts, paper, None, evaluations, seconds, evaluator, batches)


def describe(outcome: Outcome) -> list[str]:
    lines = []
    for n, front in outcome.fronts.items():
        if not front:
            lines.append(f"law {n}: no feasible design")
            continue
        fast, eff = front[-1], max(front, key=lambda e: e.efficiency)
        lines.append(f"law {n}: {len(front)} non-dominated designs from {outcome.evaluations[n]} "
                     f"evaluations; fastest {fast.speed:.4f} L/s at eta_f {fast.efficiency:.4f}, "
                     f"most efficient eta_f {eff.efficiency:.4f} at {eff.speed:.4f} L/s")
    for name, e in outcome.paper.items():
        lines.append(f"paper's {name} gait: {e.status}, {e.speed:.4f} L/s, eta_f {e.efficiency:.4f}")
    if outcome.eel is not None and outcome.fronts.get(1):
        best = max(e.efficiency for e in outcome.fronts[1])
        target = outcome.eel["efficiency"]
        lines.append(f"eel optimize: eta_f {target:.4f} at {outcome.eel['speed_body_lengths']:.4f} "
                     f"L/s; law-1 front's efficient end {best:.4f} ({(best - target) / target:+.2%})")
    return lines


def main(argv=None) -> Outcome:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--eel", default=str(DEFAULT_EEL), help="the eel binary (eel optimize)")
    ap.add_argument("--out", default="out")
    ap.add_argument("--population", type=int, default=RunConfig.population)
    ap.add_argument("--generations", type=int, default=RunConfig.generations)
    ap.add_argument("--seed", type=int, default=RunConfig.seed)
    ap.add_argument("--quick", action="store_true",
                    help=f"population {QUICK.population}, {QUICK.generations} generations")
    ap.add_argument("--laws", default="1,4", help="comma-separated gait laws (1, 4)")
    ap.add_argument("--scheduler", metavar="ADDRESS", help="address of an existing Dask scheduler")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1),
                    help="LocalCluster worker processes (without --scheduler)")
    ap.add_argument("--picture", help="where to write the picture (default OUT/pareto.png)")
    args = ap.parse_args(argv)
    config = (replace(QUICK, seed=args.seed) if args.quick
              else RunConfig(args.population, args.generations, args.seed))
    laws = tuple(int(x) for x in args.laws.split(","))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fmu_bytes = Path(args.fmu).read_bytes()

    if args.scheduler:
        from dask.distributed import Client

        client = Client(args.scheduler)
    else:
        client = local_client(args.workers)
    try:
        workers = len(client.scheduler_info()["workers"])
        print(f"Dask: {client.scheduler_info()['address']} ({workers} workers); NSGA-II "
              f"population {config.population}, {config.generations} generations, seed {config.seed}")
        outcome = run(client, fmu_bytes, config, laws)
    finally:
        cluster = None if args.scheduler else client.cluster
        client.close()
        if cluster is not None:
            cluster.close()

    outcome.eel = eel_optimum(args.eel, out / "eel_optimize")
    for n, front in outcome.fronts.items():
        write_front(front, LAWS[n], out / f"pareto_law{n}.csv")
    picture = Path(args.picture) if args.picture else out / "pareto.png"
    plot(outcome.fronts, outcome.paper, outcome.eel, picture)
    for line in describe(outcome):
        print(line)
    total = sum(outcome.evaluations.values())
    print(f"{total} evaluations in {outcome.seconds:.1f} s on {workers} workers "
          f"({outcome.seconds / max(total, 1) * 1e3:.1f} ms each)")
    print(f"wrote {', '.join(str(out / f'pareto_law{n}.csv') for n in outcome.fronts)} and {picture}")
    return outcome


if __name__ == "__main__":
    main()
