"""Shapes, dtypes and the relations between the arrays of one result (all from the
library's series; the CLI equality is in test_cli_equality.py)."""

import numpy as np
import pytest

import gearhbm


def test_response_arrays(nasa):
    r = nasa.solve(2000.0, order=10)
    n = r.order
    assert n == 10
    assert isinstance(r.dte, gearhbm.Series)
    for name, h in (("dte", n), ("xp", 2 * n), ("yp", 3 * n), ("xg", 2 * n), ("yg", 3 * n)):
        s = getattr(r, name)
        assert s.harmonics == len(s) == h, name
        for a in (s.cos, s.sin, s.amplitude, s.phase):
            assert a.dtype == np.float64 and a.shape == (h,), name
        assert s.phasor.dtype == np.complex128 and s.phasor.shape == (h,)
        assert isinstance(s.mean, float)
    assert len(r.mesh_load) == len(r.friction_force) >= 2
    assert all(s.harmonics == 2 * n for s in r.mesh_load)
    assert all(s.harmonics == 3 * n for s in r.friction_force)
    assert isinstance(r.stable, bool) and isinstance(r.max_floquet_multiplier, float)
    assert r.floquet_multipliers.dtype == np.complex128
    np.testing.assert_allclose(np.abs(r.floquet_multipliers).max(),
                               r.max_floquet_multiplier, rtol=1e-14)
    assert len(r.yp_over_xp) == n
    assert r.error_estimate is None and r.converged is None  # explicit order


def test_automatic_order_reports_its_estimate(nasa):
    r = nasa.solve(2000.0)
    assert r.order >= 8 and isinstance(r.error_estimate, float) and r.converged is True


def test_series_values(nasa):
    """`eval` is the series' value; the phasor, amplitude and phase describe the same
    harmonics (tolerance: a few ulps of |x| summed over the harmonics)."""
    s = nasa.solve(2000.0, order=6).dte
    tau = np.linspace(0.0, 1.0, 17)
    q = np.arange(1, s.harmonics + 1)
    by_phasor = s.mean + np.real(np.exp(2j * np.pi * np.outer(tau, q)) @ s.phasor)
    by_amp = s.mean + (s.amplitude * np.cos(2 * np.pi * np.outer(tau, q) + s.phase)).sum(1)
    got = s.eval(tau)
    assert got.shape == (17,) and got.dtype == np.float64
    np.testing.assert_allclose(got, by_phasor, rtol=1e-12)
    np.testing.assert_allclose(got, by_amp, rtol=1e-12)
    assert s.eval(0.25) == got[4]


def test_sweep_arrays(nasa):
    speeds = np.linspace(500.0, 6000.0, 12)
    s = nasa.sweep(speeds, harmonics=5)
    assert len(s) == 12 and s.harmonics == 5
    assert s.speed_rpm.dtype == np.float64 and s.speed_rpm.shape == (12,)
    assert s.order.dtype == np.int64 and s.order.shape == (12,)
    assert s.error_estimate.shape == (12,) and s.converged.dtype == np.bool_
    assert s.max_floquet_multiplier is None and s.stable is None
    assert s.dte.dtype == np.complex128 and s.dte.shape == (12, 5)
    assert s.dte_amplitude.shape == s.dte_phase.shape == (12, 5)
    for name, w in (("xp", 10), ("yp", 15), ("xg", 10), ("yg", 15)):
        assert getattr(s, name).shape == (12, w)
        assert getattr(s, name + "_amplitude").shape == (12, w)
    np.testing.assert_allclose(s.mesh_frequency_hz, 28 * speeds / 60.0, rtol=1e-15)
    # the polar forms follow from the phasors at the first access (hypot and atan2, as
    # numpy's abs and angle compute them) and are kept: the same array on every access
    np.testing.assert_allclose(s.dte_amplitude, np.abs(s.dte), rtol=4e-16)
    np.testing.assert_allclose(s.dte_phase, np.angle(s.dte), rtol=4e-16, atol=0.0)
    np.testing.assert_allclose(s.yg_amplitude, np.abs(s.yg), rtol=4e-16)
    assert s.dte_amplitude is s.dte_amplitude and s.xp_amplitude is s.xp_amplitude
    for name in ("min_deflection", "drive_fraction", "separated_fraction", "back_fraction"):
        assert getattr(s, name).dtype == np.float64 and getattr(s, name).shape == (12,)
    assert s.contact_loss.dtype == np.bool_ and s.contact_loss.shape == (12,)
    assert s.contact_model == "linear"
    np.testing.assert_array_equal(s.contact_loss, s.min_deflection < 0)
    # each row is that speed's solve
    r = nasa.solve(float(speeds[3]))
    # the sweep takes the pole-residue route, a solve the direct one: the library checks
    # them against each other to 1e-8 of |delta_1| (gearhbm_core::sweep::CHECK_TOLERANCE;
    # measured 4e-14 on nasa-like), so equal to that, not bit for bit
    assert s.order[3] == r.order
    np.testing.assert_allclose(s.dte_amplitude[3], r.dte.amplitude[:5], rtol=0,
                               atol=1e-8 * r.dte.amplitude[0])
    assert abs(s.min_deflection[3] - r.contact.min_deflection) <= 1e-8 * r.dte.amplitude[0]
    assert s.drive_fraction[3] == r.contact.drive_fraction


def test_sweep_accepts_lists_and_integer_arrays(nasa):
    a = nasa.sweep([1000, 2000], order=4)
    b = nasa.sweep(np.array([1000, 2000], dtype=np.int32), order=4)
    np.testing.assert_array_equal(a.dte, b.dte)
    assert a.harmonics == 4  # capped by the explicit order


def test_sweep_without_bearings_and_with_stability(cases_dir):
    case = gearhbm.Case.from_toml(cases_dir / "high-contact.toml")
    assert not case.has_bearings
    s = case.sweep([1000.0, 3000.0], harmonics=3, stability=True, order=12)
    assert s.xp is None and s.yp_amplitude is None
    assert s.max_floquet_multiplier.shape == (2,) and s.stable.dtype == np.bool_
    assert s.error_estimate is None


def test_empty_sweep(nasa):
    s = nasa.sweep(np.array([]), harmonics=4)
    assert len(s) == 0 and s.dte_amplitude.shape == (0, 4)


def test_subharmonic_fundamental(nasa):
    s = nasa.sweep([3000.0], order=8, subharmonic=2)
    assert s.subharmonic == 2
    np.testing.assert_allclose(s.fundamental_hz, s.mesh_frequency_hz / 2, rtol=1e-15)


def test_modes(nasa):
    m = nasa.modes()
    assert isinstance(m.sdof_hz, float) and m.modes_hz.shape == (3,)
    assert np.all(np.diff(m.modes_hz) > 0)
    cs = nasa.critical_speeds(orders=2, margin=0.1)
    assert len(cs) == 2 * 4 and cs.band_rpm.shape == (8, 2)
    assert cs.order.dtype == cs.mode.dtype == np.int64


def test_case_properties(nasa):
    assert nasa.pinion_teeth == 28 and nasa.has_bearings and nasa.speed_rpm == 500.0
    assert nasa.solver["method"] == "galerkin" and nasa.solver["order"] == "auto"
    assert nasa.contact == {"model": "linear"}
    assert nasa.get("friction_coefficient") == 0.04
    assert nasa.get("contact.backlash") is None
    assert "mesh.friction_coefficient" in gearhbm.NUMERIC_KEYS
    assert gearhbm.resolve_key("relief_pinion.amount") == "mesh.stiffness.relief_pinion.amount"


def test_replace_changes_the_case(nasa):
    c = nasa.replace({"mesh.damping_ratio": 0.07}, torque_pinion=31.07, order=6)
    assert c.get("torque_pinion") == 31.07 and c.get("mesh.damping_ratio") == 0.07
    assert c.solver["order"] == 6 and nasa.get("torque_pinion") == 62.14
    assert c != nasa and nasa.replace() == nasa


def test_replace_static_error_with_numpy_arrays(nasa):
    tau = np.linspace(0.0, 1.0, 17)
    e = 5e-6 * np.sin(2 * np.pi * tau)
    e[-1] = e[0]
    c = nasa.replace({"mesh.static_error.tau": tau, "mesh.static_error.e": e})
    assert c.get("mesh.static_error.e") == pytest.approx(list(e))
    assert c.solve(2000.0).dte.amplitude[0] != nasa.solve(2000.0).dte.amplitude[0]


def test_from_toml_path_text_and_dict_agree(cases_dir):
    path = cases_dir / "unequal.toml"
    a = gearhbm.Case.from_toml(path)
    b = gearhbm.Case.from_toml(str(path))
    c = gearhbm.Case.from_toml(path.read_text())
    d = gearhbm.Case.from_dict(a.to_dict())
    assert a == b == c == d
    np.testing.assert_array_equal(a.solve(900.0).dte.cos, d.solve(900.0).dte.cos)
