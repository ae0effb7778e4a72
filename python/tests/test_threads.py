"""The GIL is released while the library solves: other Python threads keep running
during a sweep, and sweeps in several threads at once give the same results as one at
a time. (How much faster threads are is measured in benches/python_dask.py, not here.)"""

import threading
import time

import numpy as np

import gearhbm

SPEEDS = np.linspace(500.0, 9000.0, 150)


def heartbeat_during(work):
    """Runs `work` in a thread while this thread counts; returns the sweep's interval
    and the times at which this thread ran Python code."""
    box = {}

    def run():
        box["start"] = time.perf_counter()
        box["result"] = work()
        box["end"] = time.perf_counter()

    t = threading.Thread(target=run)
    beats = [time.perf_counter()]
    t.start()
    while t.is_alive():
        beats.append(time.perf_counter())
    beats.append(time.perf_counter())
    t.join()
    return box, np.array(beats)


def long_enough(works):
    """`heartbeat_during` of the first of `works` (each larger than the one before) that
    takes over 0.1 s: one call, so that a GIL held through it would show as one pause of
    its whole duration, and long enough that such a pause stands far above the
    scheduler's time slices and the interpreter's 5 ms switch interval on a fast machine
    too (on a 2026 machine 2,000 speeds of nasa-like took 55 ms)."""
    for work in works:
        box, beats = heartbeat_during(work)
        duration = box["end"] - box["start"]
        if duration > 0.1:
            return box, beats, duration
    raise AssertionError(f"the largest work took {duration:.3f} s: too short to tell")


def longest_pause(beats, start, end):
    """The longest interval between two heartbeats that overlaps [start, end]."""
    lo, hi = beats[:-1], beats[1:]
    overlapping = (hi > start) & (lo < end)
    return float((hi - lo)[overlapping].max())


def test_python_runs_while_a_sweep_solves(nasa):
    """With the GIL held through the sweep, this thread could not run between the
    sweep's start and end: one pause would span the whole sweep. Released, the pauses
    are scheduler time slices (milliseconds); half the sweep's duration separates the
    two cases by a wide margin on a loaded machine too."""
    sizes = [2000, 8000, 32000]
    box, beats, duration = long_enough(
        (lambda n=n: nasa.sweep(np.linspace(100.0, 20000.0, n), threads=1)) for n in sizes
    )
    assert len(box["result"]) in sizes
    pause = longest_pause(beats, box["start"], box["end"])
    assert pause < 0.5 * duration, (pause, duration)


def test_python_runs_while_a_solve_solves(nasa):
    box, beats = heartbeat_during(
        lambda: [nasa.solve(float(rpm), order=64) for rpm in SPEEDS[:40]]
    )
    duration = box["end"] - box["start"]
    # between solves the worker thread holds the GIL for microseconds only, so the
    # longest pause is again a time slice, not a solve
    pause = longest_pause(beats, box["start"], box["end"])
    assert pause < 0.5 * duration, (pause, duration)


def test_concurrent_sweeps_agree_with_serial_ones(nasa):
    cases = [nasa, nasa.replace(torque_pinion=40.0, friction_coefficient=0.07)]
    serial = [c.sweep(SPEEDS[::5], harmonics=4) for c in cases]
    results = [None, None]

    def run(i):
        results[i] = cases[i].sweep(SPEEDS[::5], harmonics=4, threads=1)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, serial):
        np.testing.assert_array_equal(got.dte, want.dte)
        np.testing.assert_array_equal(got.order, want.order)
        np.testing.assert_array_equal(got.xp, want.xp)


def test_python_runs_while_a_continuation_or_a_map_solves(nasa, cases_dir):
    """`continuation` holds the GIL only between points (for `progress` and Ctrl-C),
    `stability_map` not at all while it computes."""
    backlash = gearhbm.Case.from_toml(cases_dir / "nasa-like-backlash.toml")
    # the same 240-point branch at higher given orders, and larger maps
    branches = ((lambda o=o: backlash.replace(order=o).continuation(
        12000.0, 19000.0, harmonics=2)) for o in (32, 128, 256))
    maps = ((lambda n=n: nasa.stability_map(np.linspace(1000.0, 40000.0, n), "damping_ratio",
                                            np.linspace(0.0, 0.05, 6), threads=1))
            for n in (200, 800, 3200))
    for works in (branches, maps):
        box, beats, duration = long_enough(works)
        pause = longest_pause(beats, box["start"], box["end"])
        assert pause < 0.5 * duration, (pause, duration)
