"""Throughput of the robustness study (examples/python/robustness_study.py) on 1 and 2
local Dask workers, Dask's overhead against the solve time, and, for comparison,
two Python threads sharing one process (the GIL is released while the library solves).

    python benches/python_dask.py [--variants 120] [--speeds 20] [--rounds 2] [--chunk 10]

Each task is `--chunk` variants' sweeps, one after the other on one thread
(`threads=1`); a worker runs one task at a time (`threads_per_worker=1`), on the study's
LocalCluster (`local_cluster`: worker processes, Dask's background work tuned down).
Printed per configuration: wall time, sweeps per second, the speed-up over one worker,
and the overhead per variant = (wall × workers / variants) − the mean seconds a sweep
took inside the workers (scheduling, pickling the cases and the arrays, transfer). An
empty task's round trip is timed too.
"""

import argparse
import importlib.util
import os
import pathlib
import sys
import threading
import time

import numpy as np

import gearhbm

REPO = pathlib.Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location(
    "robustness_study", REPO / "examples" / "python" / "robustness_study.py")
study = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = study
spec.loader.exec_module(study)


def noop(x):
    return x


def serial(cases, speeds, harmonics):
    t = time.perf_counter()
    for c in cases:
        c.sweep(speeds, harmonics=harmonics, threads=1)
    return time.perf_counter() - t


def two_threads(cases, speeds, harmonics):
    halves = [cases[0::2], cases[1::2]]
    threads = [threading.Thread(target=serial, args=(h, speeds, harmonics)) for h in halves]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    return time.perf_counter() - t


def on_dask(workers, cases, speeds, harmonics, chunk):
    from dask.distributed import Client

    with study.local_cluster(workers) as cluster, Client(cluster) as client:
        study.run_study(client, cases[: 2 * workers], speeds, harmonics, chunk)  # warm-up
        t, c = time.perf_counter(), time.process_time()
        _, _, seconds = study.run_study(client, cases, speeds, harmonics, chunk)
        wall = time.perf_counter() - t
        # this process: the client, the scheduler and the nannies of the LocalCluster
        here = time.process_time() - c
        t = time.perf_counter()
        client.gather(client.map(noop, range(len(cases)), pure=False))
        empty = (time.perf_counter() - t) / len(cases)
    return wall, seconds, empty, here


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=120)
    ap.add_argument("--speeds", type=int, default=20)
    ap.add_argument("--harmonics", type=int, default=4)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=10, help="variants per task")
    a = ap.parse_args()
    base = gearhbm.Case.from_toml(REPO / "examples" / "cases" / "nasa-like.toml")
    params = study.draw(a.variants, seed=1)
    cases = [study.variant(base, params, i) for i in range(a.variants)]
    speeds = np.linspace(1000.0, 18000.0, a.speeds)
    v = a.variants
    print(f"{v} variants x {a.speeds} speeds (auto order), {os.cpu_count()} cores, "
          f"load average at start {os.getloadavg()[0]:.1f}")
    for r in range(a.rounds):
        one = serial(cases, speeds, a.harmonics)
        two = two_threads(cases, speeds, a.harmonics)
        w1, s1, e1, h1 = on_dask(1, cases, speeds, a.harmonics, a.chunk)
        w2, s2, e2, h2 = on_dask(2, cases, speeds, a.harmonics, a.chunk)
        print(f"round {r + 1} (load {os.getloadavg()[0]:.1f}):")
        print(f"  1 thread, no Dask  {one:7.2f} s  {v / one:6.2f} sweeps/s  "
              f"({one / v * 1e3:.1f} ms per sweep)")
        print(f"  2 threads          {two:7.2f} s  {v / two:6.2f} sweeps/s  "
              f"x{one / two:.2f} over 1 thread")
        for w, wall, sec, empty, here in ((1, w1, s1, e1, h1), (2, w2, s2, e2, h2)):
            mean_wall, mean_cpu = sec.mean(axis=0)
            over = wall * w / v - mean_wall
            print(f"  Dask {w} worker{'s' if w > 1 else ' '}     {wall:7.2f} s  "
                  f"{v / wall:6.2f} sweeps/s  x{w1 / wall:.2f} over 1 worker; "
                  f"sweep in worker {mean_wall * 1e3:.1f} ms wall, {mean_cpu * 1e3:.1f} ms "
                  f"CPU; overhead per variant {over * 1e3:.1f} ms wall "
                  f"({over / mean_wall * 100:.1f} %), client+scheduler CPU per variant "
                  f"{here / v * 1e3:.1f} ms; empty task {empty * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
