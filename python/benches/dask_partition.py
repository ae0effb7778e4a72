"""Why two Dask workers are not twice one: the robustness study
(examples/python/robustness_study.py) on 1 and 2 local workers with one variant per task
and with chunks of several variants per task, beside one and two Python threads, all in
one run, with Dask's default configuration and with the example's `QUIET` one (its
background work tuned down), with what the machine's other processes took meanwhile.

    python python/benches/dask_partition.py [--variants 120] [--speeds 20] [--chunk 10]
                                            [--rounds 2]

For each configuration: wall time, sweeps per second, the speed-up over its one-worker
(or one-thread) counterpart, the CPU seconds the sweeps took (per sweep), the cores the
sweeps got on average (their CPU seconds / wall seconds; per busy worker: CPU / wall of
the tasks), the throughput per core got, and from /proc/stat the cores busy on the whole
machine and the part of them that is not this run's sweeps (other processes: on a shared
machine, the other jobs). On a machine whose cores all stay busy, the speed-up of two
workers is the ratio of the cores they got unless the throughput per core drops. Per-task overhead =
wall × workers / tasks − the tasks' own wall time in the workers.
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

REPO = pathlib.Path(__file__).resolve().parents[2]
spec = importlib.util.spec_from_file_location(
    "robustness_study", REPO / "examples" / "python" / "robustness_study.py")
study = importlib.util.module_from_spec(spec)
sys.modules[spec.name] = study
spec.loader.exec_module(study)


def cpu_jiffies():
    """(busy, total) jiffies of all cores from /proc/stat (steal counts as not ours)."""
    with open("/proc/stat") as f:
        v = [int(x) for x in f.readline().split()[1:]]
    user, nice, system, idle, iowait, irq, softirq, steal = (v + [0] * 8)[:8]
    busy = user + nice + system + irq + softirq
    return busy, busy + idle + iowait + steal


class Machine:
    """Cores busy on the whole machine over an interval."""

    def __enter__(self):
        self.b0, self.t0 = cpu_jiffies()
        return self

    def __exit__(self, *exc):
        b1, t1 = cpu_jiffies()
        self.busy_cores = (b1 - self.b0) / max(t1 - self.t0, 1) * os.cpu_count()


def chunk_task(cases, speeds, harmonics):
    """One task: the sweeps of several variants on one thread, one after the other;
    returns their DTE amplitudes and the task's wall and CPU seconds."""
    t, c = time.perf_counter(), time.process_time()
    amp = [k.sweep(speeds, harmonics=harmonics, threads=1).dte_amplitude for k in cases]
    return np.stack(amp), time.perf_counter() - t, time.process_time() - c


def on_dask(client, cases, speeds, harmonics, chunk):
    import cloudpickle

    cloudpickle.register_pickle_by_value(sys.modules[__name__])
    chunks = [cases[i:i + chunk] for i in range(0, len(cases), chunk)]
    t = time.perf_counter()
    futures = client.map(chunk_task, chunks, [speeds] * len(chunks),
                         [harmonics] * len(chunks), pure=False)
    results = client.gather(futures)
    wall = time.perf_counter() - t
    amp = np.concatenate([r[0] for r in results])
    task_wall = np.array([r[1] for r in results])
    task_cpu = np.array([r[2] for r in results])
    return wall, amp, task_wall, task_cpu


def serial(cases, speeds, harmonics):
    for k in cases:
        k.sweep(speeds, harmonics=harmonics, threads=1)


def threads(cases, speeds, harmonics, n):
    """`n` Python threads in this process, each sweeping its share of the cases; the
    sweeps run on the library's threads (`threads=1`: a pool of one), so the CPU time
    is the process's (the idle Dask scheduler in this process adds little)."""
    parts = [cases[i::n] for i in range(n)]
    ts = [threading.Thread(target=serial, args=(parts[i], speeds, harmonics))
          for i in range(n)]
    t, c = time.perf_counter(), time.process_time()
    for th in ts:
        th.start()
    for th in ts:
        th.join()
    return time.perf_counter() - t, time.process_time() - c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=120)
    ap.add_argument("--speeds", type=int, default=20)
    ap.add_argument("--harmonics", type=int, default=4)
    ap.add_argument("--chunk", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=2)
    a = ap.parse_args()
    from dask.distributed import Client, LocalCluster

    base = gearhbm.Case.from_toml(REPO / "examples" / "cases" / "nasa-like.toml")
    params = study.draw(a.variants, seed=1)
    cases = [study.variant(base, params, i) for i in range(a.variants)]
    speeds = np.linspace(1000.0, 18000.0, a.speeds)
    v = a.variants
    print(f"{v} variants x {a.speeds} speeds (auto order), chunks of {a.chunk}, "
          f"{os.cpu_count()} cores, load average {os.getloadavg()}")
    for r in range(a.rounds):
        print(f"round {r + 1} (load average {os.getloadavg()[0]:.1f}):")
        base_wall = {}
        for n in (1, 2):
            with Machine() as m:
                wall, cpu = threads(cases, speeds, a.harmonics, n)
            ours = cpu / wall
            base_wall.setdefault("threads", wall)
            print(f"  {n} thread{'s' if n > 1 else ' '} in-process              {wall:6.2f} s "
                  f"{v / wall:6.2f} sweeps/s  x{base_wall['threads'] / wall:.2f}  "
                  f"CPU {cpu / v * 1e3:5.1f} ms/sweep, got {ours:.2f} cores, "
                  f"{v / wall / ours:5.1f} sweeps/s per core; "
                  f"machine busy {m.busy_cores:.2f} cores, others ≈ "
                  f"{m.busy_cores - ours:.2f}")
        for config in ("default", "quiet"):
            for w in (1, 2):
                # one cluster at a time: an idle one would take its background share of
                # the same cores
                if config == "quiet":
                    cl = study.local_cluster(w)
                else:
                    cl = LocalCluster(n_workers=w, threads_per_worker=1, processes=True,
                                      dashboard_address=None)
                with cl, Client(cl) as client:
                    on_dask(client, cases[: 2 * w], speeds, a.harmonics, 1)  # warm-up
                    for chunk in (1, a.chunk):
                        with Machine() as m:
                            wall, amp, tw, tc = on_dask(client, cases, speeds,
                                                        a.harmonics, chunk)
                        assert amp.shape[0] == v
                        key = (config, chunk)
                        base_wall.setdefault(key, wall)
                        ours = tc.sum() / wall  # cores our workers used on average
                        over = (wall * w - tw.sum()) / len(tw)
                        print(f"  Dask {config:7s} {w} worker{'s' if w > 1 else ' '}, "
                              f"{chunk:3d}/task {wall:6.2f} s {v / wall:6.2f} sweeps/s  "
                              f"x{base_wall[key] / wall:.2f}  "
                              f"CPU {tc.sum() / v * 1e3:5.1f} ms/sweep, got {ours:.2f} "
                              f"cores ({tc.sum() / tw.sum():.2f} per busy worker), "
                              f"{v / wall / ours:5.1f} sweeps/s per core; overhead "
                              f"{over * 1e3:.1f} ms/task "
                              f"({over * len(tw) / tw.sum() * 100:.1f} %); machine busy "
                              f"{m.busy_cores:.2f} cores, others ≈ "
                              f"{m.busy_cores - ours:.2f}")


if __name__ == "__main__":
    main()
