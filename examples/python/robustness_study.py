"""A robustness study on Dask: thousands of variants of one gear pair — pinion torque,
mesh friction, mesh damping and a profile error drawn at random — each swept over the
speed range, in parallel on a cluster (or on local worker processes).

The variants are built on the client (`Case.replace`) and travel to the workers pickled
(a case pickles as its TOML text, about 1 kB); each task runs one sweep in Rust and
sends back numpy arrays. Nothing numerical happens in Python.

    python examples/python/robustness_study.py                      # 2 local workers
    python examples/python/robustness_study.py --variants 200 --workers 1
    python examples/python/robustness_study.py --scheduler tcp://HOST:8786   # a cluster

Writes `robustness.npz` (the drawn parameters and the DTE amplitudes of every variant,
speed and mesh order) and prints the spread of the peak of each mesh order.
"""

import argparse
import pathlib
import sys
import time

import numpy as np

import gearhbm

REPO = pathlib.Path(__file__).resolve().parents[2]
CASE = REPO / "examples" / "cases" / "nasa-like.toml"

# nodes of the profile error over one mesh cycle (τ = 0 … 1, equal ends: ε continuous)
TAU = np.linspace(0.0, 1.0, 33)


def draw(n, seed=0):
    """`n` variants drawn uniformly: pinion torque 0.5–1.5 × the case's (N m), friction
    coefficient 0–0.1, mesh damping ratio 0.02–0.1, and the amplitude (m) of a
    once-per-mesh profile error ε(τ) = a sin 2πτ, 0–5 µm."""
    rng = np.random.default_rng(seed)
    return {
        "torque_pinion": rng.uniform(0.5, 1.5, n),  # times the case's torque
        "friction_coefficient": rng.uniform(0.0, 0.1, n),
        "mesh.damping_ratio": rng.uniform(0.02, 0.1, n),
        "profile_error": rng.uniform(0.0, 5e-6, n),
    }


def variant(base, params, i):
    """Variant `i` of `base`: a changed copy through `Case.replace`."""
    e = params["profile_error"][i] * np.sin(2.0 * np.pi * TAU)
    e[-1] = e[0]  # sin(2π) is -2.4e-16, not 0: the table must close exactly
    return base.replace(
        {
            "mesh.damping_ratio": float(params["mesh.damping_ratio"][i]),
            "mesh.static_error.tau": TAU,
            "mesh.static_error.e": e,
        },
        torque_pinion=float(params["torque_pinion"][i] * base.get("torque_pinion")),
        friction_coefficient=float(params["friction_coefficient"][i]),
    )


# Dask's background work in every worker, nanny and scheduler, tuned down for tasks that
# are all computation: the statistical profiler samples each worker thread every 10 ms,
# the event-loop watchdog ticks every 20 ms and the system and memory monitors poll
# every 0.1-0.5 s. Measured on 2 cores, an idle LocalCluster of two worker processes
# took 0.13 cores with the defaults and 0.02 with these (docs/python.md); on a cluster,
# give the workers the same keys (environment variables in docs/python.md).
QUIET = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "5s",
    "distributed.worker.memory.monitor-interval": "5s",
}


def local_cluster(workers):
    """A LocalCluster of `workers` worker processes with one thread each (one task per
    core) and Dask's background work tuned down (`QUIET`); the workers are spawned inside
    the configuration and keep it."""
    import dask
    from dask.distributed import LocalCluster

    with dask.config.set(QUIET):
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            dashboard_address=None)


def sweep_task(case, speeds, harmonics):
    """One task on a worker: the sweep of one variant on one thread (the worker runs one
    task per core), its DTE amplitudes `(speeds, harmonics)` in m, the orders, and the
    wall and CPU seconds (of the worker process) the sweep took."""
    t, c = time.perf_counter(), time.process_time()
    s = case.sweep(speeds, harmonics=harmonics, threads=1)
    return s.dte_amplitude, s.order, time.perf_counter() - t, time.process_time() - c


def run_study(client, cases, speeds, harmonics=4, chunk=10):
    """Sweeps every case on the cluster of `client`, `chunk` variants per task; returns
    the DTE amplitudes `(variants, speeds, harmonics)`, the orders `(variants, speeds)`
    and the wall and CPU seconds of each sweep as measured in the workers `(variants, 2)`.

    A task carries several variants because one sweep (about 15 ms) is only a few times
    Dask's own cost per task (4–7 ms measured, python/benches/dask_partition.py): with
    one variant per task that overhead is 12–15 % of the work, with ten 3–5 %."""
    if __name__ != "__main__":
        # imported (a test, a notebook): the workers need not have this module, so its
        # functions travel by value, as a script's (__main__) do
        import cloudpickle

        cloudpickle.register_pickle_by_value(sys.modules[__name__])

    def task(group, speeds, harmonics):
        # a local function: Dask pickles it with cloudpickle (by value), together with
        # the module-level functions it calls
        return [sweep_task(case, speeds, harmonics) for case in group]

    if chunk < 1:
        raise ValueError(f"chunk = {chunk}: at least one variant per task")
    speeds = np.asarray(speeds, dtype=float)  # a few hundred bytes: sent with each task
    groups = [cases[i:i + chunk] for i in range(0, len(cases), chunk)]
    futures = client.map(task, groups, [speeds] * len(groups),
                         [harmonics] * len(groups), pure=False)
    results = [r for group in client.gather(futures) for r in group]
    amp = np.stack([r[0] for r in results])
    order = np.stack([r[1] for r in results])
    seconds = np.array([(r[2], r[3]) for r in results])
    return amp, order, seconds


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--variants", type=int, default=2000)
    ap.add_argument("--speeds", type=int, default=40, help="speeds per sweep")
    ap.add_argument("--from-rpm", type=float, default=1000.0)
    ap.add_argument("--to-rpm", type=float, default=18000.0)
    ap.add_argument("--harmonics", type=int, default=4, help="mesh orders kept")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler")
    ap.add_argument("--workers", type=int, default=2, help="local workers (no --scheduler)")
    ap.add_argument("--case", default=str(CASE))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--chunk", type=int, default=10, help="variants per task")
    ap.add_argument("--output", default="robustness.npz")
    a = ap.parse_args(argv)

    from dask.distributed import Client

    base = gearhbm.Case.from_toml(a.case)
    params = draw(a.variants, a.seed)
    cases = [variant(base, params, i) for i in range(a.variants)]
    speeds = np.linspace(a.from_rpm, a.to_rpm, a.speeds)
    if a.scheduler:
        client = Client(a.scheduler)
    else:
        client = Client(local_cluster(a.workers))
    with client:
        t = time.perf_counter()
        amp, order, seconds = run_study(client, cases, speeds, a.harmonics, a.chunk)
        wall = time.perf_counter() - t
    np.savez(a.output, speed_rpm=speeds, dte_amplitude=amp, order=order,
             **{k.replace(".", "_"): v for k, v in params.items()})
    print(f"{a.variants} variants x {a.speeds} speeds in {wall:.1f} s "
          f"({a.variants / wall:.1f} sweeps/s; {seconds[:, 0].mean() * 1e3:.1f} ms per "
          f"sweep in a worker) -> {a.output}")
    peak = amp.max(axis=1) * 1e6  # µm, (variants, orders)
    for q in range(amp.shape[2]):
        lo, med, hi = np.percentile(peak[:, q], [5, 50, 95])
        print(f"  mesh order {q + 1}: peak |delta| 5/50/95 % = "
              f"{lo:.3f} / {med:.3f} / {hi:.3f} um")


if __name__ == "__main__":
    main()
