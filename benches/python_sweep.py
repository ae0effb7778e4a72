"""The same sweep through the Python package and through the Rust API, side by side in
one run: `gearhbm.Case.sweep` (numpy arrays out) against `Case::sweep` timed inside the
Rust example `sweep_timing`, in alternating rounds so that the load of the machine hits
both alike. Prints both medians and their ratio (Python / Rust).

    python benches/python_sweep.py [--speeds 400] [--rounds 5] [--repeats 20] [--case F]
                                   [--method M --order N]

Needs the package installed (pip install ./python) and cargo (it builds the example).
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

import numpy as np

import gearhbm

REPO = pathlib.Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default=str(REPO / "examples" / "cases" / "nasa-like.toml"))
    ap.add_argument("--speeds", type=int, default=400)
    ap.add_argument("--from-rpm", type=float, default=500.0)
    ap.add_argument("--to-rpm", type=float, default=20000.0)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeats", type=int, default=20, help="timed sweeps per side per round")
    ap.add_argument("--method", help="with --order: override [solver] on both sides")
    ap.add_argument("--order", type=int)
    a = ap.parse_args()
    solver = {"method": a.method, "order": a.order} if a.method else {}
    extra = [a.method, str(a.order)] if a.method else []

    subprocess.run(["cargo", "build", "--release", "--quiet", "--example", "sweep_timing"],
                   cwd=REPO, check=True)
    exe = REPO / "target" / "release" / "examples" / "sweep_timing"
    speeds = np.linspace(a.from_rpm, a.to_rpm, a.speeds)
    case = gearhbm.Case.from_toml(a.case)
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        f.write("".join(f"{float(s)!r}\n" for s in speeds))  # repr: the same f64 in Rust
        speeds_file = f.name

    case.sweep(speeds, **solver)  # warm-up: the thread pool, the page cache
    rust, python = [], []
    for _ in range(a.rounds):
        out = subprocess.run([str(exe), a.case, speeds_file, str(a.repeats), *extra],
                             capture_output=True, text=True, check=True)
        r = json.loads(out.stdout)
        rust += r["seconds"]
        for _ in range(a.repeats):
            t = time.perf_counter()
            s = case.sweep(speeds, **solver)
            python.append(time.perf_counter() - t)
    # the same work on both sides: the checksums of the results agree
    assert r["sum_order"] == int(s.order.sum()), (r["sum_order"], s.order.sum())
    np.testing.assert_allclose(s.dte_amplitude[:, 0].sum(), r["sum_dte_amp_1"], rtol=1e-12)

    mr, mp = statistics.median(rust), statistics.median(python)
    print(f"{a.speeds} speeds {a.from_rpm:.0f}-{a.to_rpm:.0f} rpm, {case.origin}, "
          f"{solver or 'the case solver'}, "
          f"{a.rounds} rounds x {a.repeats} sweeps per side")
    print(f"Rust   Case::sweep   median {mr * 1e3:8.1f} ms  (min {min(rust) * 1e3:.1f})")
    print(f"Python case.sweep    median {mp * 1e3:8.1f} ms  (min {min(python) * 1e3:.1f})")
    print(f"ratio Python/Rust: median {mp / mr:.3f}, min {min(python) / min(rust):.3f}")


if __name__ == "__main__":
    main()
