#!/usr/bin/env python3
"""The peer a Python user would write for the backlash gear pair: scipy solve_ivp with
events, sweeping the speed up and down, continuing from the last state until periodic,
FFT of the last mesh period.

Model (docs/model.md section 11), written from the spec on top of the linear model of
scipy_peer.py (profile stiffness only):

    (m_e/t_c^2) d'' + sum_i G_i [k_i h(d) + c_i w d'/t_c] = F_e,     d = delta (no static error)

drive (d > 0): G_i = g_i, h = d, w = 1; separated (-b_l < d <= 0): h = 0, w = 0 (damping
"contact"); back (d <= -b_l): G_i = 1, h = d + b_l, w = 1. Time in seconds here.

Per sweep direction (up 12,000 -> 19,000 rpm, then down), per speed: from the state the
previous speed ended in (rest at the first), integrate one mesh period at a time with
solve_ivp (DOP853), the contact switches as terminal events (d = 0, d = -b_l) after which
the integration restarts in the new state, until ||x(t + t_c) - x(t)|| <= ptol (scaled);
then one more period sampled at --samples uniform points (t_eval), FFT. Error against the
reference (the nearest stable orbit of contact_reference.json, written by
`cargo bench --bench contact_time`):

    err = max_{n=1..4} |delta_n - delta_n^ref| / |delta_1^ref|,   delta_n = A_n - i B_n

Timed with time.perf_counter per speed. Prints one JSON object.

Usage: python3 scipy_contact_peer.py --reference target/contact_reference.json
       [--rtols 1e-6,1e-9] [--speeds 12000:19000:500]
"""

import argparse
import json
import math
import os
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from scipy_peer import Sdof, mesh_period  # noqa: E402  (the linear model, reused)

DRIVE, SEPARATED, BACK = 0, 1, 2


class Backlash(Sdof):
    """The linear model's coefficients split into the drive flank's (with friction) and
    the back flank's (G_i = 1)."""

    def __init__(self, case, backlash):
        super().__init__(case)
        self.bl = backlash

    def coefficients(self, tau):
        """K, C (drive: sum k_i g_i, sum c_i g_i) and K1, C1 (sum k_i, sum c_i)."""
        f0 = tau - math.floor(tau)
        k = c = k1 = c1 = 0.0
        for i in range(self.S + 1):
            r = f0 + self.S - i
            if r < 0.0 or r > self.sigma:
                continue
            ki = self.k_pair(r)
            ci = 2.0 * self.zeta * math.sqrt(ki * self.m_e)
            tp = self.tau_pi[i]
            s = 1.0 if tp <= 0 else (-1.0 if tp >= 1 else (1.0 if f0 > tp else (-1.0 if f0 < tp else 0.0)))
            g = 1.0 + s * (self.a[i] + self.b * f0)
            k += ki * g
            c += ci * g
            k1 += ki
            c1 += ci
        return k, c, k1, c1


def contact_event(level, direction):
    """Terminal event d = level crossed in `direction`."""
    def ev(t, x, st):
        return x[0] - level
    ev.terminal = True
    ev.direction = direction
    return ev


def one_period(m, t_c, y, state, rtol, atol, max_step, t_eval=None):
    """x(t_c) from x(0) = y in contact state `state`, restarting at every switch. Returns
    the end state, the contact state there, the samples (t, delta) at t_eval, and the
    number of right-hand side evaluations."""
    m_e, f_e, bl = m.m_e, m.f_e, m.bl
    # per state: the switches that leave it and the state each leads to
    leave = {
        DRIVE: [(contact_event(0.0, -1), SEPARATED)],
        SEPARATED: [(contact_event(0.0, 1), DRIVE), (contact_event(-bl, -1), BACK)],
        BACK: [(contact_event(-bl, 1), SEPARATED)],
    }

    def rhs(t, x, st):
        k, c, k1, c1 = m.coefficients(t / t_c)
        if st == DRIVE:
            force = k * x[0] + c * x[1]
        elif st == SEPARATED:
            force = 0.0
        else:
            force = k1 * (x[0] + bl) + c1 * x[1]
        return (x[1], (f_e - force) / m_e)

    t = 0.0
    samples = {}
    nfev = 0
    while t < t_c * (1 - 1e-14):
        events = [e for e, _ in leave[state]]
        te = None if t_eval is None else t_eval[t_eval >= t]
        sol = solve_ivp(rhs, (t, t_c), y, method="DOP853", rtol=rtol, atol=atol, max_step=max_step,
                        events=events, args=(state,), t_eval=te)
        if not sol.success:
            raise RuntimeError(sol.message)
        nfev += sol.nfev
        if te is not None:
            samples.update(zip(sol.t, sol.y[0]))
        if sol.status == 1:  # a contact switch ended the integration
            k = next(k for k, ts in enumerate(sol.t_events) if len(ts))
            t = float(sol.t_events[k][0])
            y = sol.y_events[k][0]
            state = leave[state][k][1]
        else:
            t = t_c
            y = sol.y[:, -1]
    return y, state, sorted(samples.items()), nfev


def solve_speed(m, case, rpm, y, state, rtol, ptol, samples, max_periods):
    t_c = mesh_period(case, rpm)
    kmean = np.mean([m.coefficients(x)[0] for x in np.linspace(0, 1, 1000, endpoint=False)])
    wn = math.sqrt(kmean / m.m_e)
    xs = m.f_e / kmean
    scale = np.array([xs, xs * wn])
    atol = rtol * scale
    # as in scipy_peer.py: no step can jump a stiffness discontinuity unnoticed
    max_step = min(t_c / 20, 2 * math.pi / wn / 4)
    nfev = 0
    for p in range(1, max_periods + 1):
        y1, state, _, n = one_period(m, t_c, y, state, rtol, atol, max_step)
        nfev += n
        change = np.max(np.abs((y1 - y) / scale))
        y = y1
        if change <= ptol:
            break
    t_eval = t_c * np.arange(samples) / samples
    y_end, state, smp, n = one_period(m, t_c, y, state, rtol, atol, max_step, t_eval=t_eval)
    nfev += n
    x = np.array([v for _, v in smp[:samples]])
    z = np.fft.rfft(x)[:5] / samples
    d = [z[0].real] + [2 * z[n] for n in range(1, 5)]
    return d, y_end, state, {"periods": p, "nfev": nfev, "last_change": float(change)}


def err(d, orbit):
    ref = [complex(orbit["dte_mean"])] + [complex(a, -b) for a, b in zip(orbit["cos"], orbit["sin"])]
    return max(abs(d[n] - ref[n]) for n in range(1, 5)) / abs(ref[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=os.path.join(ROOT, "examples/cases/nasa-like.toml"))
    ap.add_argument("--reference", default=os.path.join(ROOT, "target/contact_reference.json"))
    ap.add_argument("--backlash", type=float, default=1e-4)
    ap.add_argument("--speeds", default="12000:19000:500", help="from:to:step, rpm")
    ap.add_argument("--rtols", default="1e-6,1e-9")
    ap.add_argument("--ptol-factor", type=float, default=10.0,
                    help="periodic when the scaled period-to-period change is below this times rtol")
    ap.add_argument("--samples", type=int, default=1024, help="samples of the last mesh period")
    ap.add_argument("--max-periods", type=int, default=4000)
    args = ap.parse_args()

    with open(args.case, "rb") as f:
        case = tomllib.load(f)
    m = Backlash(case, args.backlash)
    with open(args.reference) as f:
        ref = {float(s["speed_rpm"]): s["orbits"] for s in json.load(f)["speeds"]}
    lo, hi, step = (float(v) for v in args.speeds.split(":"))
    up = list(np.arange(lo, hi + step / 2, step))
    runs = []
    for rtol in [float(r) for r in args.rtols.split(",")]:
        ptol = args.ptol_factor * rtol
        for name, speeds in (("up", up), ("down", up[::-1])):
            y, state = np.array([0.0, 0.0]), SEPARATED
            rows = []
            for rpm in speeds:
                t0 = time.perf_counter()
                d, y, state, st = solve_speed(m, case, rpm, y, state, rtol, ptol, args.samples,
                                              args.max_periods)
                secs = time.perf_counter() - t0
                orbits = ref.get(float(rpm), [])
                errors = [err(d, o) for o in orbits]
                k = int(np.argmin(errors)) if errors else None
                rows.append({"speed_rpm": float(rpm), "seconds": secs, **st,
                             "dte_amplitude_1": abs(d[1]),
                             "error": errors[k] if k is not None else None,
                             "orbit": k, "orbits_at_speed": len(orbits)})
                print(f"rtol {rtol:.0e} {name:4} {rpm:7.0f} rpm: {secs:7.3f} s, {st['periods']:4} periods, "
                      f"|d1| {abs(d[1]):.4e}, err {rows[-1]['error'] if k is not None else float('nan'):.2e}"
                      f" (orbit {k} of {len(orbits)})", file=sys.stderr)
            runs.append({"rtol": rtol, "ptol": ptol, "sweep": name, "speeds": rows,
                         "seconds_per_speed_median": float(np.median([r["seconds"] for r in rows])),
                         "seconds_per_speed_mean": float(np.mean([r["seconds"] for r in rows])),
                         "error_max": max(r["error"] for r in rows if r["error"] is not None),
                         "error_median": float(np.median([r["error"] for r in rows if r["error"] is not None]))})
    print(json.dumps({
        "peer": "scipy.integrate.solve_ivp (DOP853) with contact events, sweeping up and down, "
                "continuing from the last state until periodic, FFT of the last mesh period",
        "case": os.path.basename(args.case),
        "backlash": args.backlash,
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": __import__("scipy").__version__,
        "samples": args.samples,
        "runs": runs,
    }, indent=1))


if __name__ == "__main__":
    main()
