"""A learned heading controller for EelSwimmer: a small numpy policy trained on the
Gymnasium environment `EelSwimmer/Heading-v0` by CMA-ES (the `cma` package), every
candidate's rollouts evaluated as a Dask task, then compared with the PI controller of
examples/heading_control.py on the same set-point sequence and the same reward.

The policy maps the environment's observation (heading error, yaw rate, forward speed,
sin and cos of the wave phase) through one hidden layer of HIDDEN tanh units to the
turn curvature, tanh-squashed to the action's bound (1/m, as the PI's). Its fitness is
the mean episode return over TRAIN_EPISODES episodes whose set-point sequences come
from fixed seeds (the same for every candidate, so candidates are compared on the same
episodes and the run is deterministic for a given --seed, whatever the number of
workers).

The comparison episode: from steady straight swimming, set-point 0, then +90 degrees
at 2 s, then -45 degrees at 12 s, 22 s in all (the turns of heading_control.py). For
each controller: the reward, the RMS heading error, the time until the heading
averaged over the last gait period stays within 5 degrees of each new set-point, and
the actuation energy.

    .venv/bin/python examples/learn_heading.py [--fmu target/fmu/EelSwimmer.fmu] [--out out]
        [--generations 250] [--workers 2] [--scheduler tcp://HOST:PORT] [--seed 1] [--quick]

writes out/learn_heading.png (learning curve, both paths, both headings),
out/learn_heading.json and out/policy.npz. --quick trains two generations on one short
episode, for the tests.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import heading_control as hc
from heading_pi import HeadingPI

HIDDEN = 6
OBSERVATIONS = 5
TRAIN_EPISODES = 6
TRAIN_SECONDS = 20.0
EVALUATION = [(0.0, 0.0), (2.0, math.pi / 2), (12.0, -math.pi / 4)]
EVALUATION_SECONDS = 22.0
U_MAX = hc.U_MAX


@dataclass(frozen=True)
class Policy:
    """u = U_MAX tanh(w2 . tanh(W1 o + b1) + b2), o the observation."""

    parameters: np.ndarray

    @staticmethod
    def size() -> int:
        return HIDDEN * OBSERVATIONS + HIDDEN + HIDDEN + 1

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        p = self.parameters
        n1 = HIDDEN * OBSERVATIONS
        w1 = p[:n1].reshape(HIDDEN, OBSERVATIONS)
        b1 = p[n1:n1 + HIDDEN]
        w2 = p[n1 + HIDDEN:n1 + 2 * HIDDEN]
        b2 = p[-1]
        hidden = np.tanh(w1 @ observation + b1)
        return np.array([U_MAX * math.tanh(float(w2 @ hidden + b2))], dtype=np.float32)


_ENVS: dict[tuple[str, float], object] = {}


def _fmu_file(fmu_bytes: bytes) -> str:
    """The FMU written once per worker process (keyed by content)."""
    key = hashlib.sha256(fmu_bytes).hexdigest()
    path = Path(tempfile.gettempdir()) / f"eelswimmer-learn-{key[:16]}.fmu"
    if not path.exists():
        # Workers of one machine race here: each writes its own file, then renames.
        partial = path.with_suffix(f".{os.getpid()}.part")
        partial.write_bytes(fmu_bytes)
        os.replace(partial, path)
    return str(path)


def environment(fmu_bytes: bytes, episode_seconds: float):
    """One Heading-v0 per worker process and episode length: its steady-swimming start
    state is made once and restored at every reset."""
    import gymnasium

    import eelswimmer  # noqa: F401  (registers the environments)

    key = (hashlib.sha256(fmu_bytes).hexdigest(), episode_seconds)
    if key not in _ENVS:
        _ENVS[key] = gymnasium.make("EelSwimmer/Heading-v0", fmu=_fmu_file(fmu_bytes),
                                    episode_seconds=episode_seconds)
    return _ENVS[key]


def rollout(env, controller, seed: int | None = None, setpoints=None) -> dict:
    """One episode; `controller(observation, info)` gives the action. Returns the
    return and the trace."""
    options = {"setpoints": setpoints} if setpoints is not None else None
    observation, info = env.reset(seed=seed, options=options)
    trace = {k: [info[k]] for k in ("time", "heading", "setpoint", "x", "y", "actuation_energy")}
    trace["turn"] = [0.0]
    total = 0.0
    while True:
        action = controller(observation, info)
        observation, reward, terminated, truncated, info = env.step(action)
        total += float(reward)
        for k in ("time", "heading", "setpoint", "x", "y", "actuation_energy"):
            trace[k].append(info[k])
        trace["turn"].append(float(np.asarray(action).ravel()[0]))
        if terminated or truncated:
            break
    return {"return": total, **{k: np.array(v) for k, v in trace.items()}}


def fitness(parameters: np.ndarray, fmu_bytes: bytes, seeds: tuple[int, ...], seconds: float) -> float:
    """Minus the mean return of the policy over the episodes of `seeds` (CMA-ES minimises)."""
    env = environment(fmu_bytes, seconds)
    policy = Policy(np.asarray(parameters, float))
    returns = [rollout(env, lambda o, _i: policy(o), seed=s)["return"] for s in seeds]
    return -float(np.mean(returns))


def train(fmu_bytes: bytes, client, generations: int, seed: int, seeds: tuple[int, ...],
          seconds: float, popsize: int | None = None) -> tuple[np.ndarray, list[dict]]:
    import cma

    options = {"seed": seed, "verbose": -9, "maxiter": generations}
    if popsize:
        options["popsize"] = popsize
    es = cma.CMAEvolutionStrategy(np.zeros(Policy.size()), 0.5, options)
    shared = client.scatter(fmu_bytes, broadcast=True)
    curve = []
    while not es.stop():
        candidates = es.ask()
        started = time.perf_counter()
        futures = client.map(fitness, candidates, fmu_bytes=shared, seeds=seeds, seconds=seconds, pure=False)
        values = client.gather(futures)
        es.tell(candidates, values)
        curve.append({"generation": len(curve) + 1, "best_return": -min(values),
                      "mean_return": -float(np.mean(values)), "wall_s": time.perf_counter() - started,
                      "evaluations": len(candidates)})
        print(f"  generation {len(curve)}: best return {curve[-1]['best_return']:.4f}, "
              f"mean {curve[-1]['mean_return']:.4f} ({curve[-1]['wall_s']:.1f} s)")
    return np.asarray(es.result.xbest, float), curve


def pi_controller(design: hc.Design, control_step: float):
    """heading_control.py's PI on the heading averaged over the last gait period."""
    pi = HeadingPI(design.kp, design.ti, control_step, round(1.0 / hc.FREQUENCY / control_step), U_MAX)

    def control(_observation, info):
        return np.array([pi.update(info["setpoint"], info["heading"])], dtype=np.float32)

    return control


def mean_over_period(t: np.ndarray, heading: np.ndarray) -> np.ndarray:
    window = max(1, round(1.0 / hc.FREQUENCY / (t[1] - t[0])))
    out = np.empty_like(heading)
    for i in range(len(heading)):
        out[i] = heading[max(0, i - window + 1):i + 1].mean()
    return out


def metrics(trace: dict) -> dict:
    t, psi, r = trace["time"], trace["heading"], trace["setpoint"]
    error = np.arctan2(np.sin(r - psi), np.cos(r - psi))
    mean = mean_over_period(t, psi)
    settle = hc.segment_settling(t, np.degrees(mean), [math.degrees(s) for _, s in EVALUATION],
                                 [s for s, _ in EVALUATION], hc.TOLERANCE_DEG)
    return {"return": trace["return"], "rms_heading_error_deg": float(np.degrees(np.sqrt(np.mean(error ** 2)))),
            "time_within_5deg_s": settle[1:],
            "actuation_energy_J": float(trace["actuation_energy"][-1] - trace["actuation_energy"][0])}


def client_for(scheduler: str | None, workers: int):
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                           dashboard_address=":0")
    return Client(cluster), cluster


def plot(curve, learned, pi, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_c, ax_h, ax_p) = plt.subplots(1, 3, figsize=(15, 4.5))
    ax_c.plot([c["generation"] for c in curve], [c["best_return"] for c in curve], label="best")
    ax_c.plot([c["generation"] for c in curve], [c["mean_return"] for c in curve], label="mean")
    ax_c.set(xlabel="CMA-ES generation", ylabel="mean return over the training episodes",
             title="Learning curve")
    ax_c.legend()
    for label, trace in (("learned policy", learned), ("PI (heading_control.py)", pi)):
        ax_h.plot(trace["time"], np.degrees(trace["heading"]), label=label)
        ax_p.plot(trace["x"], trace["y"], label=label)
    ax_h.step(learned["time"], np.degrees(learned["setpoint"]), where="post", color="k", lw=0.8,
              label="set-point")
    ax_h.set(xlabel="time (s)", ylabel="heading (deg)", title="Heading on the comparison episode")
    ax_h.legend(fontsize=8)
    ax_p.set(xlabel="x (m)", ylabel="y (m)", title="Paths")
    ax_p.set_aspect("equal", adjustable="datalim")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", default=str(hc.DEFAULT_FMU))
    parser.add_argument("--out", default="out")
    parser.add_argument("--generations", type=int, default=250)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--scheduler", default=None, help="tcp://HOST:PORT of an existing Dask scheduler")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="two generations on one short episode")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fmu_bytes = Path(args.fmu).read_bytes()
    generations = 2 if args.quick else args.generations
    seeds = (101,) if args.quick else tuple(range(101, 101 + TRAIN_EPISODES))
    seconds = 6.0 if args.quick else TRAIN_SECONDS
    client, cluster = client_for(args.scheduler, args.workers)
    try:
        started = time.perf_counter()
        best, curve = train(fmu_bytes, client, generations, args.seed, seeds, seconds,
                            popsize=6 if args.quick else None)
        training_wall = time.perf_counter() - started
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    np.savez(out / "policy.npz", parameters=best, hidden=HIDDEN)
    env = environment(fmu_bytes, EVALUATION_SECONDS)
    policy = Policy(best)
    learned = rollout(env, lambda o, _i: policy(o), setpoints=EVALUATION)
    design = hc.design(hc.identify(args.fmu))
    pi = rollout(env, pi_controller(design, env.unwrapped.control_step), setpoints=EVALUATION)
    result = {"generations": len(curve), "evaluations": sum(c["evaluations"] for c in curve),
              "training_wall_s": training_wall, "workers": args.workers if not args.scheduler else None,
              "curve": curve, "learned": metrics(learned), "pi": metrics(pi)}
    plot(curve, learned, pi, out / "learn_heading.png")
    (out / "learn_heading.json").write_text(json.dumps(result, indent=2))
    print("learned:", json.dumps(result["learned"]))
    print("PI:     ", json.dumps(result["pi"]))
    return result


if __name__ == "__main__":
    main()
