"""The package reports what the command line prints: `solve --format json`, `modes`,
`sweep --format json` and `sweep` CSV, value by value.

Both go through the same library calls, so the numbers are expected to be identical;
the JSON and CSV print shortest round-trip decimals, which read back to the same f64.
The tolerance 1e-12 (relative) only leaves room for that last step and would catch any
difference of computation (a different order, method or formula changes digits far
above it)."""

import csv
import io
import json

import numpy as np
import pytest

import gearhbm

RTOL = 1e-12

# every key of `solve --format json`: a key the CLI gains must be exposed here too
SOLVE_KEYS = {
    "speed_rpm", "model", "mesh_frequency_hz", "fundamental_hz", "order", "method",
    "coefficients", "subharmonic", "error_estimate", "converged", "contact_ratio",
    "pitch_point", "m_e", "f_e", "stable", "max_floquet_multiplier", "dte",
    "mesh_load", "friction_force", "contact",
}
BEARING_KEYS = {"xp", "yp", "xg", "yg", "yp_over_xp"}
CONTACT_FLOATS = ("min_deflection", "drive_fraction", "separated_fraction", "back_fraction")


def close(actual, expected, what):
    np.testing.assert_allclose(
        np.asarray(actual, dtype=float), np.asarray(expected, dtype=float),
        rtol=RTOL, atol=0.0, err_msg=what,
    )


# A Sweep of H harmonics computes the bearing motion only to the harmonics it keeps, the
# JSON rows are whole responses: the loads' products then come from FFTs of different
# lengths, which agree to their round-off, about 1e-15 of a series' largest harmonic
# (test truncated_outputs_are_the_first_harmonics_of_the_whole_ones in the Rust suite).
# 1e-13 of the largest harmonic leaves a factor of 100 for that, and the receptance ratio
# between harmonics.
SERIES_ATOL = 1e-13


def close_series(actual, expected, what):
    expected = np.asarray(expected, dtype=float)
    np.testing.assert_allclose(
        np.asarray(actual, dtype=float), expected,
        rtol=RTOL, atol=SERIES_ATOL * np.abs(expected).max(), err_msg=what,
    )


def same_optional(actual, expected, what):
    if expected is None:
        assert actual is None, what
    elif isinstance(expected, bool):
        assert actual is expected, what
    else:
        close(actual, expected, what)


def same_series(s, j, what):
    assert isinstance(s, gearhbm.Series)
    close(s.mean, j["mean"], what + ".mean")
    for name in ("cos", "sin", "amplitude", "phase"):
        arr = getattr(s, name)
        assert arr.dtype == np.float64 and arr.shape == (len(j[name]),), what + name
        close(arr, j[name], f"{what}.{name}")
    close(s.phasor.real, j["cos"], what + ".phasor.real")
    close(-s.phasor.imag, j["sin"], what + ".phasor.imag")


def same_response(r, j):
    assert SOLVE_KEYS <= set(j), set(j) - SOLVE_KEYS
    assert set(j) - SOLVE_KEYS in (set(), BEARING_KEYS), set(j) - SOLVE_KEYS
    for key in ("model", "method", "coefficients", "order", "subharmonic"):
        assert getattr(r, key) == j[key], key
    for key in ("speed_rpm", "mesh_frequency_hz", "fundamental_hz", "contact_ratio",
                "pitch_point", "m_e", "f_e"):
        close(getattr(r, key), j[key], key)
    for key in ("error_estimate", "converged", "stable", "max_floquet_multiplier"):
        same_optional(getattr(r, key), j[key], key)
    same_series(r.dte, j["dte"], "dte")
    for key in ("model", "contact_loss", "impact"):
        assert getattr(r.contact, key) == j["contact"][key], "contact." + key
    for key in ("min_deflection", "drive_fraction", "separated_fraction", "back_fraction"):
        close(getattr(r.contact, key), j["contact"][key], "contact." + key)
    for name in ("mesh_load", "friction_force"):
        got = getattr(r, name)
        assert len(got) == len(j[name]), name
        for s, js in zip(got, j[name]):
            same_series(s, js, f"{name}[{js['pair']}]")
    if "xp" in j:
        for name in ("xp", "yp", "xg", "yg"):
            same_series(getattr(r, name), j[name], name)
        assert len(r.yp_over_xp) == len(j["yp_over_xp"])
        for a, b in zip(r.yp_over_xp, j["yp_over_xp"]):
            same_optional(a, b, "yp_over_xp")
    else:
        assert r.xp is None and r.yp_over_xp is None


CASE_FILES = ["nasa-like", "unequal", "high-contact", "geometry", "geometry-relief"]

SOLVER_SETTINGS = [
    ({}, []),
    ({"method": "fixed", "order": 5, "coefficients": "truncated"},
     ["--method", "fixed", "--order", "5", "--coefficients", "truncated"]),
    ({"method": "collocation", "order": 8, "points": 40},
     ["--method", "collocation", "--order", "8", "--points", "40"]),
    ({"method": "time", "order": 8}, ["--method", "time", "--order", "8"]),
    ({"order": 12, "subharmonic": 2}, ["--order", "12", "--subharmonic", "2"]),
    ({"tolerance": 1e-3, "max_order": 64}, ["--tolerance", "1e-3", "--max-order", "64"]),
]


@pytest.mark.parametrize("name", CASE_FILES)
@pytest.mark.parametrize("rpm", [700.0, 4321.5])
def test_solve_equals_cli_json_per_case(cli, cases_dir, name, rpm):
    path = cases_dir / f"{name}.toml"
    r = gearhbm.Case.from_toml(path).solve(rpm)
    same_response(r, cli.json("solve", path, "--speed-rpm", rpm))


@pytest.mark.parametrize("kw,flags", SOLVER_SETTINGS, ids=lambda x: str(x))
def test_solve_equals_cli_json_per_method(cli, cases_dir, kw, flags):
    path = cases_dir / "nasa-like.toml"
    r = gearhbm.Case.from_toml(path).solve(2500.0, **kw)
    same_response(r, cli.json("solve", path, "--speed-rpm", 2500.0, *flags))


def test_solve_default_speed_equals_cli(cli, cases_dir):
    path = cases_dir / "nasa-like.toml"
    same_response(gearhbm.Case.from_toml(path).solve(), cli.json("solve", path))


def test_sixdof_solve_equals_cli_json(cli, cases_dir):
    path = cases_dir / "nasa-like.toml"
    r = gearhbm.Case.from_toml(path).solve(3000.0, model="6dof", method="time", order=8)
    assert r.model == "6dof"
    same_response(r, cli.json("solve", path, "--speed-rpm", 3000.0, "--model", "6dof",
                              "--method", "time", "--order", "8"))


@pytest.mark.parametrize("name", ["nasa-like", "unequal"])
def test_modes_equal_cli_json(cli, cases_dir, name):
    path = cases_dir / f"{name}.toml"
    case = gearhbm.Case.from_toml(path)
    j = json.loads(cli.run("modes", path, "--orders", 3, "--margin", 0.15))
    m = case.modes()
    close(m.mean_mesh_stiffness, j["mean_mesh_stiffness"], "k_m")
    close(m.sdof_hz, j["sdof_hz"], "sdof_hz")
    close(m.modes_hz, j["modes_hz"], "modes_hz")
    cs = case.critical_speeds(orders=3, margin=0.15)
    rows = j["critical_speeds_rpm"]
    assert len(cs) == len(rows)
    assert cs.order.tolist() == [x["order"] for x in rows]
    assert cs.mode.tolist() == [x["mode"] for x in rows]
    close(cs.speed_rpm, [x["speed_rpm"] for x in rows], "speed_rpm")
    close(cs.band_rpm, [x["band_rpm"] for x in rows], "band_rpm")


def padded(values, width):
    out = np.zeros(width)
    n = min(width, len(values))
    out[:n] = values[:n]
    return out


@pytest.mark.parametrize("name,to,flags,kw", [
    ("nasa-like", 9000, [], {}),
    ("nasa-like", 9000, ["--order", "5"], {"order": 5}),
    ("nasa-like", 9000, ["--stability", "--method", "galerkin", "--order", "20"],
     {"stability": True, "order": 20}),
    # the backlash law up to the mesh resonance, where the teeth separate (about 9,400 to
    # 17,600 rpm): the fractions differ from row to row
    ("nasa-like-backlash", 17000, [], {}),
])
def test_sweep_equals_cli_json(cli, cases_dir, name, to, flags, kw):
    path = cases_dir / f"{name}.toml"
    rows = cli.json("sweep", path, "--from", 500, "--to", to, "--steps", 7, "--quiet",
                    *flags)
    speeds = [x["speed_rpm"] for x in rows]
    s = gearhbm.Case.from_toml(path).sweep(speeds, harmonics=6, **kw)
    h = s.harmonics
    assert h == min(6, kw.get("order", 6))
    close(s.speed_rpm, speeds, "speed_rpm")
    close(s.mesh_frequency_hz, [x["mesh_frequency_hz"] for x in rows], "mesh")
    close(s.fundamental_hz, [x["fundamental_hz"] for x in rows], "fundamental")
    assert s.order.tolist() == [x["order"] for x in rows]
    for name in ("error_estimate", "max_floquet_multiplier"):
        want = [x[name] for x in rows]
        if want[0] is None:
            assert getattr(s, name) is None, name
        else:
            close(getattr(s, name), want, name)
    if rows[0]["stable"] is None:
        assert s.stable is None
    else:
        assert s.stable.tolist() == [x["stable"] for x in rows]
    close(s.dte_mean, [x["dte"]["mean"] for x in rows], "dte_mean")
    contact = [x["contact"] for x in rows]
    assert {c["model"] for c in contact} == {s.contact_model}
    for key in CONTACT_FLOATS:
        arr = getattr(s, key)
        assert arr.dtype == np.float64 and arr.shape == (len(rows),), key
        close(arr, [c[key] for c in contact], key)
    assert s.contact_loss.dtype == np.bool_
    assert s.contact_loss.tolist() == [c["contact_loss"] for c in contact]
    if s.contact_model == "backlash":
        assert s.separated_fraction.max() > 0 and s.drive_fraction.min() < 1
    for i, x in enumerate(rows):
        d = x["dte"]
        close(s.dte_amplitude[i], padded(d["amplitude"], h), f"dte_amplitude[{i}]")
        close(s.dte_phase[i], padded(d["phase"], h), f"dte_phase[{i}]")
        close(s.dte[i].real, padded(d["cos"], h), f"dte[{i}].real")
        close(-s.dte[i].imag, padded(d["sin"], h), f"dte[{i}].imag")
        for name, w in (("xp", 2 * h), ("yp", 3 * h), ("xg", 2 * h), ("yg", 3 * h)):
            close_series(getattr(s, name + "_amplitude")[i], padded(x[name]["amplitude"], w),
                         f"{name}_amplitude[{i}]")
            close_series(getattr(s, name)[i].real, padded(x[name]["cos"], w), f"{name}[{i}]")


@pytest.mark.parametrize("name,to,flags,kw", [
    ("nasa-like", 12000, ["--harmonics", "5"], {"harmonics": 5}),
    ("unequal", 12000, ["--harmonics", "3", "--stability"],
     {"harmonics": 3, "stability": True}),
    ("high-contact", 12000, ["--order", "3"], {"order": 3}),
    # up to the resonance of the backlash case, where the teeth separate
    ("nasa-like-backlash", 17000, ["--harmonics", "3"], {"harmonics": 3}),
])
def test_sweep_equals_cli_csv(cli, cases_dir, name, to, flags, kw):
    """The CSV's columns, read back, are the Sweep's arrays (and as many of them)."""
    path = cases_dir / f"{name}.toml"
    text = cli.run("sweep", path, "--from", 800, "--to", to, "--steps", 9, "--quiet",
                   *flags)
    table = list(csv.DictReader(io.StringIO(text)))
    speeds = [float(r["speed_rpm"]) for r in table]
    s = gearhbm.Case.from_toml(path).sweep(speeds, **kw)
    h = s.harmonics
    assert sum(c.startswith("dte_amp_") for c in table[0]) == h
    col = lambda c: [float(r[c]) for r in table]  # noqa: E731
    close(s.mesh_frequency_hz, col("mesh_hz"), "mesh_hz")
    assert s.order.tolist() == [int(r["order"]) for r in table]
    if table[0]["error_estimate"]:
        close(s.error_estimate, col("error_estimate"), "error_estimate")
    else:
        assert s.error_estimate is None
    close(s.dte_mean, col("dte_mean"), "dte_mean")
    for q in range(1, h + 1):
        close(s.dte_amplitude[:, q - 1], col(f"dte_amp_{q}"), f"dte_amp_{q}")
    if s.xp_amplitude is not None:
        for q in range(1, 2 * h + 1):
            close(s.xp_amplitude[:, q - 1], col(f"xp_amp_{q}"), f"xp_amp_{q}")
        for q in range(1, 3 * h + 1):
            close(s.yp_amplitude[:, q - 1], col(f"yp_amp_{q}"), f"yp_amp_{q}")
    else:
        assert not any(c.startswith("xp_amp_") for c in table[0])
    if "max_floquet_multiplier" in table[0]:
        close(s.max_floquet_multiplier, col("max_floquet_multiplier"), "multiplier")
    else:
        assert s.max_floquet_multiplier is None
    # the contact columns: min_deflection always; the linear model's contact_loss flag,
    # or the backlash model's fractions in its place
    close(s.min_deflection, col("min_deflection"), "min_deflection")
    if s.contact_model == "linear":
        assert "drive_fraction" not in table[0]
        assert s.contact_loss.tolist() == [r["contact_loss"] == "1" for r in table]
    else:
        assert s.contact_model == "backlash" and "contact_loss" not in table[0]
        for key in ("drive_fraction", "separated_fraction", "back_fraction"):
            close(getattr(s, key), col(key), key)
        assert s.contact_loss.tolist() == [float(r["min_deflection"]) < 0 for r in table]
        assert s.contact_loss.any() and not s.contact_loss.all()


def test_replace_equals_cli_on_edited_file(cli, cases_dir, tmp_path):
    """`replace` is editing the file: the CLI on the written TOML gives the same JSON."""
    case = gearhbm.Case.from_toml(cases_dir / "nasa-like.toml").replace(
        {"mesh.damping_ratio": 0.03}, torque_pinion=40.0, friction_coefficient=0.07
    )
    path = tmp_path / "edited.toml"
    path.write_text(case.to_toml())
    same_response(case.solve(3100.0), cli.json("solve", path, "--speed-rpm", 3100.0))
