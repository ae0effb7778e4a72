#!/usr/bin/env python3
"""How honest the automatic order's error estimate is, on randomly generated pairs.

  python3 tests/random/auto_order.py collect  --seeds 300 400 [--high-contact] [--bin PATH] > S.jsonl
  python3 tests/random/auto_order.py evaluate S.jsonl [S2.jsonl ...] [--tolerance 1e-4]

`collect` draws the pairs of random_pairs.py, and at four speeds of each (two log-uniform
in 300-30,000 rpm, one within 10 % of the first critical speed, one within 10 % of half of
it: the speeds where the convergence with N is least regular) solves the linear model at
every order N = 4, 8, ..., 512 (`--order N`), by the default, and by the shooting reference
(`--method time --order 16`, exact to about 1e-10). It writes one JSON line per speed with
the complex mesh harmonics 0-4 of each.

`evaluate` runs the rule of gearhbm-core/src/hbm/auto.rs on those sequences, offline and
exactly (orders from the natural-frequency harmonic, which is the first critical speed
over the speed; changes c_N over harmonics 0-4 relative to |delta_1|; ratio r; credit
min(r, R_MAX) where 2 < r <= R_REGULAR, R_FIRST_MAX in place of R_MAX at the first ratio from a start at 8,
AFTER_DROP_FACTOR times the change where r > R_REGULAR, --first-change times the first change; Richardson
extrapolation when the ratio is stable), checks that it picks the
order the CLI's default picked, and prints, at the order where it stops: the true error
(harmonics 0-4 against the reference, relative to |delta_1| of the reference), the ratio
error / estimate, how often that ratio exceeds 1, and the largest true error. Candidate
rules can be tried by editing `rule` (only its arithmetic, no solves, so a change is
evaluated in a second). Needs Python 3 and a release build of the CLI.
"""
import argparse, json, math, os, random, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import random_pairs  # noqa: E402

ORDERS = [4, 8, 16, 32, 64, 128, 256, 512]


def solve(binary, path, rpm, *args):
    """random_pairs.solve at `rpm`, with the complex mesh harmonics 0-4 of delta."""
    d, _ = random_pairs.solve(binary, path, "--speed-rpm", f"{rpm:.3f}", *args)
    if d is None:
        return None, None
    t = d["dte"]
    z = [[t["mean"], 0.0]] + [[t["cos"][i], -t["sin"][i]] if i < len(t["cos"]) else [0.0, 0.0] for i in range(4)]
    return z, d


def collect(o):
    os.makedirs(o.dir, exist_ok=True)
    for seed in range(*o.seeds):
        text, kind, eps = random_pairs.pair(seed, o.high_contact)
        path = os.path.join(o.dir, f"pair{seed}{'h' if o.high_contact else ''}.toml")
        open(path, "w").write(text)
        modes = json.loads(subprocess.run([o.bin, "modes", path], capture_output=True, text=True, check=True).stdout)
        crit = next(c["speed_rpm"] for c in modes["critical_speeds_rpm"] if c["mode"] == 0 and c["order"] == 1)
        r = random.Random(seed * 31 + 7)
        speeds = [math.exp(r.uniform(math.log(300), math.log(30000))) for _ in range(2)]
        speeds += [crit * r.uniform(0.9, 1.1), crit * r.uniform(0.45, 0.55)]
        for rpm in speeds:
            ref, _ = solve(o.bin, path, rpm, "--method", "time", "--order", "16")
            line = {"seed": seed, "high_contact": o.high_contact, "kind": kind, "contact_ratio": eps,
                    "rpm": rpm, "critical_rpm": crit}
            if ref is None:
                print(json.dumps({**line, "refused": True}), flush=True)
                continue
            seq = {str(n): solve(o.bin, path, rpm, "--order", str(n))[0] for n in ORDERS}
            z, d = solve(o.bin, path, rpm)
            line.update(ref=ref, seq=seq, default={"order": d["order"], "estimate": d["error_estimate"], "z": z})
            print(json.dumps(line), flush=True)


C = lambda p: complex(p[0], p[1])  # noqa: E731


def orders(h, max_order=256, first_min=8):
    """hbm::auto::orders for subharmonic 1 (first_min: MIN_FIRST_ORDER)."""
    want, first = max(0.5 * h, first_min), first_min
    while first < want and first <= max_order // 4:
        first *= 2
    out, n = [], first
    while n <= max_order:
        out.append(n)
        n *= 2
    return out


def change(a, b):
    """hbm::auto::change_estimate: harmonics 0-4, relative to |delta_1| of b."""
    s = abs(C(b[1])) or abs(C(b[0]))
    return max(abs(C(x) - C(y)) for x, y in zip(a, b)) / s


def rule(seq, ords, tol, r_max=4.0, r_regular=32.0, r_extrapolation=8.0, stable_log2=0.5,
         first_change=1.0, r_first_max=3.0, first_min=8, after_drop=3.0):
    """hbm::auto::solve_auto_with on solutions known by their harmonics 0-4."""
    prev, c_prev, r_prev = None, None, None
    for n in ords:
        z = seq[str(n)]
        if prev is not None:
            c = change(prev, z)
            r = (c_prev / c if c > 0 else math.inf) if c_prev is not None else None
            credit = r_first_max if r_prev is None and ords[0] <= first_min else r_max
            if r is None:
                est = first_change * c
            elif 2 < r <= r_regular:
                est = c / (min(r, credit) - 1)
            elif r > r_regular:
                est = after_drop * c
            else:
                est = c
            stable = (r is not None and r_prev is not None and r > 2 and r_prev > 2 and math.isfinite(r)
                      and math.isfinite(r_prev) and abs(math.log2(r) - math.log2(r_prev)) < stable_log2)
            if est < tol or n == ords[-1]:
                if stable:
                    f = 1 / (min(r, r_prev, r_extrapolation) - 1)
                    z = [[((1 + f) * C(a) - f * C(b)).real, ((1 + f) * C(a) - f * C(b)).imag] for a, b in zip(z, prev)]
                return n, est, z
            r_prev, c_prev = r, c
        prev = z
    return None


def evaluate(o):
    rows = [json.loads(l) for f in o.files for l in open(f)]
    rows = [d for d in rows if not d.get("refused") and all(d["seq"].values())]
    lies, worst, largest, mismatched, levels = [], 0.0, (0.0, None), 0, 0
    for d in rows:
        # the CLI's maximum, or the highest order the file has (collected before 512 was)
        top = min(o.max_order, max(int(k) for k in d["seq"]))
        ords = orders(d["critical_rpm"] / d["rpm"], max_order=top, first_min=o.first_order)
        n, est, z = rule(d["seq"], ords, o.tolerance, r_regular=o.r_regular,
                         first_change=o.first_change, r_first_max=o.r_first_max, first_min=o.first_order,
                         after_drop=o.after_drop)
        if o.tolerance == 1e-4 and n != d["default"]["order"]:
            mismatched += 1
        levels += ords.index(n) + 1
        err = max(abs(C(x) - C(y)) for x, y in zip(z, d["ref"])) / abs(C(d["ref"][1]))
        worst = max(worst, err / est)
        largest = max(largest, (err, (d["seed"], round(d["rpm"]), n)))
        if err > est:
            lies.append((err / est, d["seed"], d["high_contact"], round(d["rpm"]), round(d["critical_rpm"]), n, err, est))
    print(f"{len(rows)} speeds, tolerance {o.tolerance:g}: orders tried per speed {levels / len(rows):.2f}; "
          f"estimate below the error at {len(lies)} ({100 * len(lies) / len(rows):.1f} %), "
          f"largest error/estimate {worst:.2f}; largest error {largest[0]:.2e} (seed, rpm, N = {largest[1]})")
    if o.tolerance == 1e-4:
        print(f"orders different from the default of the CLI that collected: {mismatched}")
    for q, seed, hc, rpm, crit, n, err, est in sorted(lies, reverse=True)[:o.show]:
        print(f"  error/estimate {q:5.2f}  seed {seed}{' (high contact)' if hc else ''} {rpm} rpm "
              f"(critical {crit}) N {n}: error {err:.2e}, estimate {est:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("collect")
    c.add_argument("--seeds", nargs=2, type=int, default=[300, 320])
    c.add_argument("--high-contact", action="store_true")
    c.add_argument("--bin", default=os.environ.get("GEARHBM_BIN", "target/release/gearhbm"))
    c.add_argument("--dir", default=os.path.join(os.environ.get("TMPDIR", "/tmp"), "gearhbm_auto_order"))
    e = sub.add_parser("evaluate")
    e.add_argument("files", nargs="+")
    e.add_argument("--tolerance", type=float, default=1e-4)
    e.add_argument("--show", type=int, default=10)
    e.add_argument("--first-order", type=int, default=8, help="MIN_FIRST_ORDER (4 before 2026-12-24)")
    e.add_argument("--max-order", type=int, default=512, help="max_order (256 before 2026-12-25)")
    e.add_argument("--r-regular", type=float, default=32.0, help="R_REGULAR (inf before 2026-12-24)")
    e.add_argument("--first-change", type=float, default=1.0,
                   help="a factor on the first change (1 in the rule; 1.5 was measured and not kept)")
    e.add_argument("--r-first-max", type=float, default=3.0, help="R_FIRST_MAX (4 before 2026-12-25)")
    e.add_argument("--after-drop", type=float, default=3.0,
                   help="AFTER_DROP_FACTOR (1 before the stall pair of 2026-12-25)")
    o = ap.parse_args()
    collect(o) if o.cmd == "collect" else evaluate(o)


if __name__ == "__main__":
    main()
