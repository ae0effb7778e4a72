#!/usr/bin/env python3
"""Cross-check gearhbm on randomly generated spur gear pairs, through the CLI's JSON.

  python3 tests/random/random_pairs.py linear   [--seeds 0 20] [--bin PATH]
  python3 tests/random/random_pairs.py backlash [--seeds 0 30] [--bin PATH]

Each seed draws a standard-geometry pair (module 2-5 mm, 18-90 teeth, 20/22.5/25 deg,
addendum 0.9-1.15 module, or with --high-contact a contact ratio above 2), a stiffness of
kind profile, table or rectangular, friction, damping, torque and in 30 % of the pairs a
static error. `linear` solves 3 speeds of 300-30,000 rpm by the default (automatic order)
and by the shooting reference (`--method time --order 8`) and prints the error of mesh
orders 1-4 relative to |delta_1| beside the automatic order's estimate ("LIE" where the
error is above it). `backlash` adds [contact] (backlash 0.05 mm, 0.1 mm, 0.2 mm or inf,
either damping law) and compares the two methods at 0.5-1.1 times the first critical
speed; "DIFF" marks speeds where they report different orbits (where several coexist,
each method reports the one its start reaches, docs/contact.md). Needs only Python 3 and
a release build of the CLI (cargo build --release; --bin or GEARHBM_BIN to point to it).
"""
import argparse, json, math, os, random, subprocess, tempfile

def pair(seed, high_contact):
    r = random.Random(seed)
    m = r.uniform(2e-3, 5e-3)
    if high_contact:
        z1 = r.randint(40, 70); z2 = r.randint(z1, 110)
        al = math.radians(r.choice([16.0, 17.5])); ha = r.uniform(1.2, 1.3)
    else:
        z1 = r.randint(18, 45); z2 = r.randint(z1, 90)
        al = math.radians(r.choice([20.0, 22.5, 25.0])); ha = r.uniform(0.9, 1.15)
    rb1, rb2 = m * z1 * math.cos(al) / 2, m * z2 * math.cos(al) / 2
    ra1, ra2 = m * (z1 / 2 + ha), m * (z2 / 2 + ha)
    a = m * (z1 + z2) / 2
    eps = (math.sqrt(ra1**2 - rb1**2) + math.sqrt(ra2**2 - rb2**2) - a * math.sin(al)) / (math.pi * m * math.cos(al))
    w = r.uniform(0.01, 0.03)  # face width, m: steel disks
    inertia = lambda z: 7800 * math.pi / 2 * w * (m * z / 2) ** 4
    mass = lambda z: 7800 * math.pi * w * (m * z / 2) ** 2
    kind = r.choice(["profile", "rectangular", "table"])
    kk = r.uniform(1.0e8, 4.0e8) * w / 0.02
    if kind == "profile":
        points = r.randint(3, 7)
        rho = sorted([0.0, eps] + [r.uniform(0, eps) for _ in range(points - 2)])
        stiffness = f'kind = "profile"\nrho = {json.dumps(rho)}\nk = {json.dumps([kk * r.uniform(0.2, 1.0) for _ in rho])}\n'
    elif kind == "rectangular":
        stiffness = f'kind = "rectangular"\nk = {kk}\n'
    else:
        tau = [i / 16 for i in range(17)]
        cols = "".join(
            f"k{p} = {json.dumps([kk * (0.6 + 0.3 * math.sin(2 * math.pi * t + p + r.uniform(0, 1))) for t in tau])}\n"
            for p in range(math.ceil(eps)))
        stiffness = f'kind = "table"\ntau = {json.dumps(tau)}\n{cols}'
    mu, zeta = r.uniform(0, 0.1), r.uniform(0.02, 0.1)
    torque = r.uniform(20, 400) * w / 0.02 * (m / 3e-3)
    text = f"""[pair]
pinion_teeth = {z1}
gear_teeth = {z2}
base_radius_pinion = {rb1!r}
base_radius_gear = {rb2!r}
outside_radius_pinion = {ra1!r}
outside_radius_gear = {ra2!r}
center_distance = {a!r}
pressure_angle_deg = {math.degrees(al)!r}
inertia_pinion = {inertia(z1)!r}
inertia_gear = {inertia(z2)!r}
mass_pinion = {mass(z1)!r}
mass_gear = {mass(z2)!r}
[load]
torque_pinion = {torque!r}
[mesh]
friction_coefficient = {mu!r}
damping_ratio = {zeta!r}
[mesh.stiffness]
{stiffness}"""
    if r.random() < 0.3:
        text += "[mesh.static_error]\ntau = [0.0, 0.25, 0.5, 0.75]\ne = [%r, %r, %r, %r]\n" % tuple(r.uniform(-3e-6, 3e-6) for _ in range(4))
    return text, kind, eps

def solve(binary, path, *args):
    p = subprocess.run([binary, "solve", path, "--format", "json", *args], capture_output=True, text=True)
    return (json.loads(p.stdout), None) if p.returncode == 0 else (None, p.stderr.strip())

def error(a, b):
    z = lambda d, n: complex(d["cos"][n - 1], -d["sin"][n - 1])
    return max(abs(z(a, n) - z(b, n)) for n in range(1, 5)) / abs(z(b, 1))

def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("model", choices=["linear", "backlash"])
    ap.add_argument("--seeds", nargs=2, type=int, default=[0, 20])
    ap.add_argument("--high-contact", action="store_true")
    ap.add_argument("--bin", default=os.environ.get("GEARHBM_BIN", "target/release/gearhbm"))
    o = ap.parse_args()
    worst, counts = 0.0, {"agree": 0, "differ": 0, "refused": 0}
    with tempfile.TemporaryDirectory() as tmp:
        for seed in range(*o.seeds):
            text, kind, eps = pair(seed, o.high_contact)
            if o.model == "backlash":
                r = random.Random(seed * 13 + 5)
                b = r.choice(["5e-5", "1e-4", "2e-4", "inf"])
                text += f'[contact]\nmodel = "backlash"\nbacklash = {b}\ndamping = "{r.choice(["contact", "always"])}"\n'
            path = os.path.join(tmp, f"pair{seed}.toml")
            open(path, "w").write(text)
            if o.model == "linear":
                r = random.Random(seed * 7 + 1)
                speeds = [math.exp(r.uniform(math.log(300), math.log(30000))) for _ in range(3)]
            else:
                modes = json.loads(subprocess.run([o.bin, "modes", path], capture_output=True, text=True, check=True).stdout)
                crit = next(c["speed_rpm"] for c in modes["critical_speeds_rpm"] if c["mode"] == 0 and c["order"] == 1)
                speeds = [f * crit for f in (0.5, 0.8, 0.9, 1.0, 1.1)]
            for rpm in speeds:
                hbm, e1 = solve(o.bin, path, "--speed-rpm", f"{rpm:.3f}")
                ref, e2 = solve(o.bin, path, "--speed-rpm", f"{rpm:.3f}", "--method", "time", "--order", "8")
                label = f"seed {seed:3d} {kind:11s} eps {eps:.2f} rpm {rpm:8.0f}"
                if hbm is None or ref is None:
                    counts["refused"] += 1
                    print(f"{label} refused: {(e1 or e2)[:160]}")
                    continue
                err, est = error(hbm["dte"], ref["dte"]), hbm["error_estimate"]
                if o.model == "linear":
                    worst = max(worst, err / est)
                    print(f"{label} N {hbm['order']:3d} error {err:.2e} estimate {est:.2e} {'LIE' if err > est else ''}")
                else:
                    same = err < 1e-4
                    counts["agree" if same else "differ"] += 1
                    c, d = hbm["contact"], ref["contact"]
                    print(f"{label} N {hbm['order']:3d} error {err:.2e} separated {c['separated_fraction']:.3f}/{d['separated_fraction']:.3f} stable {hbm['stable']}/{ref['stable']} {'' if same else 'DIFF'}")
    print(f"largest error / estimate: {worst:.3f}" if o.model == "linear" else counts)

if __name__ == "__main__":
    main()
