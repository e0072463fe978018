"""How examples/pareto.py's NSGA-II scales with Dask workers (a benchmark, not a test).

    .venv/bin/python examples/pareto_scale.py [--workers 1,2] [--population 40]
                                              [--generations 30] [--law 1]

Runs one fixed NSGA-II (default: pareto.SHORT on law 1, seed 1) on a LocalCluster of
each worker count, on a cluster already started (start-up is timed apart), and prints
the wall time, the number of evaluations, and the cost per evaluation: the runs' own
time (measured inside each task) and the wall time divided by the evaluations.

The estimate for many workers splits the one-worker wall time T1 into the serial part
S = T1 - W (pymoo's generations, Dask's scheduling and transfers, this process; W is
the summed time of the FMU runs themselves) and the parallel part W. With n workers a
generation cannot finish before its slowest run, and no more than `population`
runs are in flight, so the parallel part is estimated per generation by greedy list
scheduling of its measured run times on n workers (in submission order, as Dask
assigns them), summed over the generations. Also printed: the plain Amdahl fit
T(n) = s + p / n through the 1- and 2-worker wall times, which ignores that cap.
"""
from __future__ import annotations

import argparse
import heapq
import time
from pathlib import Path

import pareto


def makespan(task_seconds: list[float], workers: int) -> float:
    """Wall time of running the tasks in order on `workers` identical workers, each
    task going to the first free worker (s)."""
    free = [0.0] * min(workers, max(len(task_seconds), 1))
    heapq.heapify(free)
    for t in task_seconds:
        heapq.heappush(free, heapq.heappop(free) + t)
    return max(free)


def timed_run(workers: int, fmu_bytes: bytes, config: pareto.RunConfig, law: int):
    started = time.perf_counter()
    client = pareto.local_client(workers)
    startup = time.perf_counter() - started
    try:
        outcome = pareto.run(client, fmu_bytes, config, laws=(law,))
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
    return startup, outcome


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--fmu", default=str(pareto.DEFAULT_FMU))
    ap.add_argument("--workers", default="1,2", help="comma-separated worker counts")
    ap.add_argument("--population", type=int, default=pareto.SHORT.population)
    ap.add_argument("--generations", type=int, default=pareto.SHORT.generations)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--law", type=int, default=1, choices=(1, 4))
    ap.add_argument("--estimate", type=int, default=100, help="worker count to extrapolate to")
    args = ap.parse_args(argv)
    fmu_bytes = Path(args.fmu).read_bytes()
    config = pareto.RunConfig(args.population, args.generations, args.seed)
    counts = [int(x) for x in args.workers.split(",")]
    print(f"NSGA-II law {args.law}, population {config.population}, {config.generations} "
          f"generations, seed {config.seed}")
    walls, fronts, task_times = {}, {}, {}
    for n in counts:
        startup, outcome = timed_run(n, fmu_bytes, config, args.law)
        # The paper's two gaits are evaluated after the timed NSGA-II: not counted.
        evaluations = outcome.evaluations[args.law]
        batches = outcome.evaluator.batch_task_seconds[:outcome.batches]
        own = sum(map(sum, batches))
        walls[n], fronts[n] = outcome.seconds, outcome.fronts
        task_times[n] = batches
        print(f"{n} worker(s): {outcome.seconds:6.2f} s wall (cluster start-up {startup:.1f} s "
              f"apart), {evaluations} evaluations, {own / evaluations * 1e3:.2f} ms per run "
              f"inside the task, {outcome.seconds / evaluations * 1e3:.2f} ms wall per "
              f"evaluation, {own / outcome.seconds:.2f} runs' time per wall second")
    # Equality, not repr: an Evaluation's wall time (`seconds`) is not part of it.
    first = next(iter(fronts.values()))
    if any(front != first for front in fronts.values()):
        print("warning: the fronts differ between worker counts")
    t1 = walls.get(1)
    if t1 is not None:
        # The one-worker run's own run times: there, nothing else competes for the task.
        work = sum(map(sum, task_times[1]))
        serial = t1 - work
        parallel = sum(makespan(b, args.estimate) for b in task_times[1])
        print(f"1 worker: serial part {serial:.2f} s ({serial / t1:.0%}), parallel part "
              f"{work:.2f} s; {len(task_times[1])} generations")
        print(f"estimate for {args.estimate} workers: {serial + parallel:.2f} s = serial "
              f"{serial:.2f} s + {parallel:.2f} s of generation makespans (each generation "
              f"waits for its slowest run; at most {config.population} runs in flight)")
        if 2 in walls:
            p = 2.0 * (t1 - walls[2])
            s = t1 - p
            if p <= 0:
                print("Amdahl fit through 1 and 2 workers: 2 workers were not faster (the "
                      "cores are shared? compare the ms per run inside the task)")
                return
            print(f"Amdahl fit through 1 and 2 workers: serial {s:.2f} s, parallel {p:.2f} s, "
                  f"T({args.estimate}) = {s + p / args.estimate:.2f} s "
                  f"(speed-up {t1 / (s + p / args.estimate):.1f})")


if __name__ == "__main__":
    main()
