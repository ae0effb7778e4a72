#!/usr/bin/env python3
"""The peer a Python user would write today: scipy solve_ivp from rest through the
transient, FFT of the last mesh cycle.

SDOF model of docs/model.md §1–§4, written from the spec (profile stiffness only):

    m_e d2/dt2 delta + C(t) d/dt delta + K(t) delta = F_e,
    K = sum_i k_i g_i,  C = sum_i c_i g_i,  g_i = 1 + s_i (a_i + b f0),
    c_i = 2 zeta sqrt(k_i m_e),  k_i(tau) = k_pair(f0 + S - i) in contact, else 0,
    s_i = sgn(p_i - L_AP).

Per speed: integrate from rest (delta = delta' = 0) with solve_ivp until the transient
has decayed below `--decay` (relative), sample the last mesh cycle uniformly
(t_eval, i.e. solve_ivp's dense output), FFT, compare delta_1..delta_4
(delta_n = A_n - i B_n) with a reference:

    err = max_{n=1..4} |delta_n - delta_n^ref| / |delta_1^ref|

For every speed the loosest rtol (of 1e-3, 3e-4, 1e-4, ...) whose error is within the
target (the automatic order's own error from --reference, else --target) is chosen,
and that solve is timed with time.perf_counter (best and median of --repeat runs).

Prints one JSON object. Usage:
    python3 scipy_peer.py [--case CASE.toml] [--reference REF.json] [--speeds 500,2000]
REF.json has the layout of tests/data/nasa-like.expected.json ("speeds": [{"speed_rpm",
"dte_amplitude", "dte_phase", optionally "auto_error"}]); the default is that file
(speeds 500, 2000, 3000, 6000 only), `cargo bench --bench hbm` writes one for all six
speeds to $CARGO_TARGET_DIR/hbm_reference.json.
"""

import argparse
import bisect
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


class Sdof:
    """docs/model.md §1–§4 for a case with a single-pair stiffness profile."""

    def __init__(self, case):
        p = case["pair"]
        zp, zg = p["pinion_teeth"], p["gear_teeth"]
        rbp, rbg = p["base_radius_pinion"], p["base_radius_gear"]
        rap, rag = p["outside_radius_pinion"], p["outside_radius_gear"]
        l, alpha = p["center_distance"], math.radians(p["pressure_angle_deg"])
        jp, jg = p["inertia_pinion"], p["inertia_gear"]
        u = zg / zp
        lam = 2 * math.pi * rbp / zp
        l_xy = l * math.sin(alpha)
        l_ya = math.sqrt(rag**2 - rbg**2)
        l_xd = math.sqrt(rap**2 - rbp**2)
        l_xa = l_xy - l_ya
        l_ap = l_ya - u * l_xy / (u + 1)
        sigma = (l_xd - l_xa) / lam
        if sigma < 1:
            raise ValueError("contact ratio below 1")
        self.sigma = sigma
        self.S = S = int(math.floor(sigma))
        self.tau_p = l_ap / lam
        load = case["load"]
        tp = load["torque_pinion"]
        tg = load.get("torque_gear", u * tp)
        jb = jg * rbp**2 + jp * rbg**2
        self.m_e = jp * jg / jb
        self.f_e = (tp * jg * rbp + tg * jp * rbg) / jb
        mesh = case["mesh"]
        mu = mesh.get("friction_coefficient", 0.0)
        self.zeta = mesh.get("damping_ratio", 0.0)
        self.b = mu / jb * lam * (jg * rbp - jp * rbg)
        self.a = [
            mu / jb * (l_xa * jg * rbp + l_ya * jp * rbg + (S - i) * lam * (jg * rbp - jp * rbg))
            for i in range(S + 1)
        ]
        st = mesh["stiffness"]
        if st.get("kind") != "profile" or "file" in st:
            raise ValueError("only an inline [mesh.stiffness] kind = \"profile\" is implemented")
        rho, k = list(st["rho"]), list(st["k"])
        # Cut at sigma, interpolating the value there (docs/model.md §4, item 2).
        if rho[-1] > sigma:
            j = bisect.bisect_right(rho, sigma)
            ks = k[j - 1] + (k[j] - k[j - 1]) * (sigma - rho[j - 1]) / (rho[j] - rho[j - 1])
            rho, k = rho[:j] + [sigma], k[:j] + [ks]
        elif rho[-1] < sigma - 1e-6:
            raise ValueError(f"profile ends short of the contact ratio {sigma}")
        self.rho, self.k = rho, k
        # tau of pair i's switch, and the breakpoints of K, C within one cycle.
        self.tau_pi = [self.tau_p - (S - i) for i in range(S + 1)]
        br = {0.0}
        for i in range(S + 1):
            # contact limits: f0 + S - i in {0, sigma}
            for lim in (0.0, sigma):
                t = lim - (S - i)
                if 0 <= t < 1:
                    br.add(t)
            if 0 < self.tau_pi[i] < 1:
                br.add(self.tau_pi[i])
            for r in rho:
                t = r - (S - i)
                if 0 <= t < 1:
                    br.add(t)
        self.breakpoints = sorted(br)

    def k_pair(self, r):
        """Piecewise-linear profile; a repeated rho is a jump (value after it)."""
        rho, k = self.rho, self.k
        j = bisect.bisect_right(rho, r)
        if j == 0:
            return k[0]
        if j >= len(rho):
            return k[-1]
        r0, r1 = rho[j - 1], rho[j]
        return k[j - 1] + (k[j] - k[j - 1]) * (r - r0) / (r1 - r0)

    def kc(self, tau):
        """K(tau), C(tau)."""
        f0 = tau - math.floor(tau)
        kk = cc = 0.0
        for i in range(self.S + 1):
            r = f0 + self.S - i
            if r < 0.0 or r > self.sigma:
                continue
            ki = self.k_pair(r)
            tp = self.tau_pi[i]
            s = 1.0 if tp <= 0 else (-1.0 if tp >= 1 else (1.0 if f0 > tp else (-1.0 if f0 < tp else 0.0)))
            g = 1.0 + s * (self.a[i] + self.b * f0)
            kk += ki * g
            cc += 2.0 * self.zeta * math.sqrt(ki * self.m_e) * g
        return kk, cc


def mesh_period(case, rpm):
    return 2 * math.pi / (case["pair"]["pinion_teeth"] * rpm * 2 * math.pi / 60)


def solve_speed(sys_, t_c, rtol, decay, samples, method):
    """From rest to the periodic response; returns delta_n (n = 0..4) of the last cycle,
    of the cycle before (a convergence check) and solver statistics."""
    m_e, f_e = sys_.m_e, sys_.f_e
    kc = sys_.kc

    def rhs(t, y):
        k, c = kc(t / t_c)
        return (y[1], (f_e - c * y[1] - k * y[0]) / m_e)

    # Transient: e^{-zeta w_n t} with w_n from the mean stiffness (sampled), to `decay`.
    kmean = np.mean([kc(x)[0] for x in np.linspace(0, 1, 1000, endpoint=False)])
    wn = math.sqrt(kmean / m_e)
    cycles = max(2, math.ceil(math.log(1 / decay) / (sys_.zeta * wn) / t_c) + 1)
    t_end = cycles * t_c
    delta_static = f_e / kmean
    atol = rtol * delta_static
    # Two last cycles, sampled uniformly (dense output at t_eval).
    t_eval = np.concatenate([
        (cycles - 2) * t_c + t_c * np.arange(samples) / samples,
        (cycles - 1) * t_c + t_c * np.arange(samples) / samples,
    ])
    # max_step: a fraction of the mesh period and of the natural period, so that the
    # adaptive controller cannot step across a stiffness jump in one step unnoticed.
    max_step = min(t_c / 20, 2 * math.pi / wn / 4)
    sol = solve_ivp(rhs, (0.0, t_end), (0.0, 0.0), method=method, rtol=rtol, atol=atol,
                    t_eval=t_eval, max_step=max_step)
    if not sol.success:
        raise RuntimeError(sol.message)
    x = sol.y[0]
    last = 2 * np.fft.rfft(x[samples:])[:5] / samples
    prev = 2 * np.fft.rfft(x[:samples])[:5] / samples
    last[0] /= 2
    prev[0] /= 2
    return last, prev, {"cycles": cycles, "nfev": int(sol.nfev), "max_step_s": max_step,
                        "atol": atol}


def err(d, ref):
    """max_{n=1..4} |delta_n - ref_n| / |ref_1|."""
    return max(abs(d[n] - ref[n]) for n in range(1, 5)) / abs(ref[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", default=os.path.join(ROOT, "examples/cases/nasa-like.toml"))
    ap.add_argument("--reference", default=os.path.join(ROOT, "tests/data/nasa-like.expected.json"))
    ap.add_argument("--speeds", default="500,1000,2000,3000,4000,6000")
    ap.add_argument("--target", type=float, default=1e-4,
                    help="error target where the reference gives no auto_error")
    ap.add_argument("--decay", type=float, default=1e-6,
                    help="relative size of the transient left at the last cycle")
    ap.add_argument("--samples", type=int, default=512, help="samples per mesh cycle")
    ap.add_argument("--method", default="DOP853", help="solve_ivp method (RK45, DOP853)")
    ap.add_argument("--rtol", type=float, default=None, help="fixed rtol (skip the rtol search)")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    with open(args.case, "rb") as f:
        case = tomllib.load(f)
    sys_ = Sdof(case)
    with open(args.reference) as f:
        refdata = json.load(f)
    refs = {}
    for s in refdata["speeds"]:
        d = [complex(s.get("dte_mean", 0.0))] + [
            a * complex(math.cos(p), math.sin(p))
            for a, p in zip(s["dte_amplitude"][:4], s["dte_phase"][:4])
        ]
        refs[float(s["speed_rpm"])] = (d, s.get("auto_error"))

    rtols = [1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9, 1e-10]
    out = []
    for rpm in [float(x) for x in args.speeds.split(",")]:
        t_c = mesh_period(case, rpm)
        ref, auto_err = refs.get(rpm, (None, None))
        target = auto_err if auto_err is not None else args.target
        entry = {"speed_rpm": rpm, "target_error": target}
        if ref is None:
            entry["note"] = "no reference at this speed; rtol not calibrated"
        chosen = None
        if args.rtol is not None or ref is None:
            rtol = args.rtol if args.rtol is not None else 1e-7
            d, dp, st = solve_speed(sys_, t_c, rtol, args.decay, args.samples, args.method)
            chosen = (rtol, d, dp, st)
        else:
            for rtol in rtols:
                d, dp, st = solve_speed(sys_, t_c, rtol, args.decay, args.samples, args.method)
                chosen = (rtol, d, dp, st)
                if err(d, ref) <= target:
                    break
        rtol, d, dp, st = chosen
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            solve_speed(sys_, t_c, rtol, args.decay, args.samples, args.method)
            times.append(time.perf_counter() - t0)
        times.sort()
        entry.update({
            "method": args.method,
            "rtol": rtol,
            **st,
            "seconds_best": times[0],
            "seconds_median": times[len(times) // 2],
            "last_vs_previous_cycle": max(abs(d[n] - dp[n]) for n in range(1, 5)) / abs(d[1]),
            "dte_mean": d[0].real,
            "dte_amplitude": [abs(d[n]) for n in range(1, 5)],
            "dte_phase": [math.atan2(d[n].imag, d[n].real) for n in range(1, 5)],
        })
        if ref is not None:
            entry["error_vs_reference"] = err(d, ref)
            entry["error_per_harmonic"] = [abs(d[n] - ref[n]) / abs(ref[n]) for n in range(1, 5)]
            entry["mean_error"] = abs(d[0].real - ref[0].real) / abs(ref[0].real) if ref[0] else None
        out.append(entry)
        print(f"{rpm:7.0f} rpm rtol {rtol:.0e}: {entry['seconds_median']*1e3:9.2f} ms, "
              f"err {entry.get('error_vs_reference', float('nan')):.2e} (target {target:.2e})",
              file=sys.stderr)
    print(json.dumps({
        "peer": "scipy.integrate.solve_ivp from rest + FFT of the last mesh cycle",
        "case": os.path.basename(args.case),
        "reference": args.reference,
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": __import__("scipy").__version__,
        "decay": args.decay,
        "samples_per_cycle": args.samples,
        "speeds": out,
    }, indent=1))


if __name__ == "__main__":
    main()
