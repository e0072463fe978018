"""Environment steps per second of EelSwimmer/Heading-v0 and DepthHeading-v0 on one core,
against the bare FMU doing the same steps, so the Python layer's overhead is stated.

For each environment, over whole episodes (reset, then 400 steps of 50 ms) with the
same seeded uniform random actions:

- `gymnasium.make`: the registered env with Gymnasium's default wrappers
  (OrderEnforcing, PassiveEnvChecker), as a training loop sees it;
- `unwrapped`: the env's own step;
- `bare fmpy`: fmpy's FMU2Slave alone, no Gymnasium, no eelswimmer: per step the same
  setReal of the action's inputs, one doStep and one getReal of the same outputs; per
  episode one setFMUState of the same saved state;
- `setReal+doStep`: the FMU's own cost (setReal and doStep through fmpy, no getReal).

Each loop runs `--repeats` times, interleaved with the others, and the fastest run
counts (the others are slowed by whatever else the machine does). The overhead column
is (time per step - bare fmpy time per step). Since the FMU's time varies from run to
run by more than the Python layer costs, the `no doStep` rows time the same loops with
fmi2DoStep replaced by a no-op: what is left is the Python layer (fmpy's and
eelswimmer's) and the FMU's own work in fmi2SetReal and fmi2GetReal (it evaluates its
outputs for the new inputs: more in 3-D), the same in every loop of a row's group. Not a test: the numbers depend on the
machine and its load.

    .venv/bin/python examples/env_speed.py [--fmu target/fmu/EelSwimmer.fmu] [--episodes 5] [--repeats 5] [--cpu 0]
"""
from __future__ import annotations

import argparse
import os
import time

import gymnasium
import numpy as np
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave

import eelswimmer
from eelswimmer.envs import DepthHeadingEnv, HeadingEnv

STEPS = 400  # per episode: 20 s of 50 ms steps
CONTROL_STEP = 0.05  # s
TARGETS = {"EelSwimmer/Heading-v0": 5000, "EelSwimmer/DepthHeading-v0": 2000}  # steps/s
CLASSES = {"EelSwimmer/Heading-v0": HeadingEnv, "EelSwimmer/DepthHeading-v0": DepthHeadingEnv}


def actions_for(space: gymnasium.spaces.Box, episodes: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.uniform(space.low, space.high, (episodes, STEPS, *space.shape)).astype(np.float32)


def no_step(*args) -> int:
    return 0  # fmi2OK


def time_env(env, actions: np.ndarray, stub_step: bool = False) -> float:
    """Seconds per step, resets included; stub_step: fmi2DoStep a no-op."""
    slave = env.unwrapped._slave
    if stub_step:
        slave.fmi2DoStep = no_step
    try:
        start = time.perf_counter()
        for episode in actions:
            env.reset(seed=0)
            for a in episode:
                env.step(a)
        return (time.perf_counter() - start) / actions[:, :, 0].size
    finally:
        if stub_step:
            del slave.fmi2DoStep  # back to the class's method


def time_bare(fmu: str, env_class, actions: np.ndarray, read_outputs: bool = True,
              stub_step: bool = False) -> float:
    """Seconds per step of fmpy alone on the same steps from the same saved state."""
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=eelswimmer.unzipped(fmu),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bare")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0)
    slave.setReal([vr["initial.speed"]], [0.75])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    slave.doStep(0.0, 6.0)
    saved = slave.getFMUState()
    if stub_step:
        slave.fmi2DoStep = no_step
    inputs = [vr[n] for n in env_class.ACTION_INPUTS]
    outputs = [vr[n] for n in env_class.OUTPUTS]
    start = time.perf_counter()
    for episode in actions:
        slave.setFMUState(saved)
        t = 6.0
        for a in episode:
            slave.setReal(inputs, a.tolist())
            slave.doStep(t, CONTROL_STEP, 0)
            t += CONTROL_STEP
            if read_outputs:
                slave.getReal(outputs)
    elapsed = time.perf_counter() - start
    if stub_step:
        del slave.fmi2DoStep
    slave.freeFMUState(saved)
    slave.terminate()
    slave.freeInstance()
    return elapsed / actions[:, :, 0].size


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=None, help="FMI 2 archive (default: eelswimmer.find_fmu())")
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--cpu", type=int, default=None, help="pin the process to this core")
    args = ap.parse_args(argv)
    if args.cpu is not None:
        os.sched_setaffinity(0, {args.cpu})
    fmu = str(eelswimmer.find_fmu(args.fmu))
    rows = {}
    for env_id, env_class in CLASSES.items():
        made = gymnasium.make(env_id, fmu=fmu, control_step=CONTROL_STEP)
        actions = actions_for(made.action_space, args.episodes)
        time_env(made, actions[:1])  # warm-up: the checker's first-step checks, caches
        loops = {
            "gymnasium.make": lambda: time_env(made, actions),
            "unwrapped": lambda: time_env(made.unwrapped, actions),
            "bare fmpy": lambda: time_bare(fmu, env_class, actions),
            "setReal+doStep": lambda: time_bare(fmu, env_class, actions, read_outputs=False),
            "gymnasium.make, no doStep": lambda: time_env(made, actions, stub_step=True),
            "unwrapped, no doStep": lambda: time_env(made.unwrapped, actions, stub_step=True),
            "bare fmpy, no doStep": lambda: time_bare(fmu, env_class, actions, stub_step=True),
        }
        best = {name: float("inf") for name in loops}
        for _ in range(args.repeats):
            for name, loop in loops.items():
                best[name] = min(best[name], loop())
        rows[env_id] = best
        made.close()
    print(f"{'environment':28} {'loop':26} {'steps/s':>9} {'us/step':>8} {'overhead us':>12}")
    for env_id, times in rows.items():
        for loop, per_step in times.items():
            bare = times["bare fmpy, no doStep" if "no doStep" in loop else "bare fmpy"]
            overhead = f"{(per_step - bare) * 1e6:+.1f}" if not loop.startswith(("bare", "setReal")) else ""
            print(f"{env_id:28} {loop:26} {1 / per_step:9.0f} {per_step * 1e6:8.1f} {overhead:>12}")
        verdict = "meets" if 1 / times["gymnasium.make"] >= TARGETS[env_id] else "misses"
        print(f"{'':28} target {TARGETS[env_id]} steps/s: {verdict} it through gymnasium.make")
    return rows


if __name__ == "__main__":
    main()
