"""`Case.continuation` is `gearhbm continue`: the branch of the backlash model through its
folds, point by point equal to the command line's JSON and CSV (both call the library's
`Case::continue_branch`; 1e-12 relative leaves room only for the decimal printing, as in
test_cli_equality.py), with the errors as CaseError naming the key or argument.

The range 12,000–19,000 rpm of examples/cases/nasa-like-backlash.toml runs up through the
resonance, turns back at the upper fold (≈ 13,800 rpm on the way down: the jump of a
run-down) and again at the lower one (≈ 9,400 rpm), then up to 19,000 rpm: about 240
points, under two seconds."""

import csv
import io

import numpy as np
import pytest

import gearhbm
from test_cli_equality import close, padded

FROM, TO = 12000.0, 19000.0


@pytest.fixture(scope="module")
def backlash_path(cases_dir):
    return cases_dir / "nasa-like-backlash.toml"


@pytest.fixture(scope="module")
def backlash(backlash_path):
    return gearhbm.Case.from_toml(backlash_path)


@pytest.fixture(scope="module")
def branch_and_json(cli, backlash, backlash_path):
    j = cli.json("continue", backlash_path, "--from", FROM, "--to", TO, "--quiet")
    # all the JSON's harmonics: H = the branch's order
    b = backlash.continuation(FROM, TO, harmonics=j["order"])
    return b, j


def test_branch_equals_cli_json(branch_and_json):
    b, j = branch_and_json
    pts = j["points"]
    assert isinstance(b, gearhbm.Branch) and len(b) == len(pts)
    for key in ("method", "order", "subharmonic", "complete", "end", "converged"):
        assert getattr(b, key) == j[key], key
    assert b.harmonics == j["order"]
    close(b.error_estimate, j["error_estimate"], "error_estimate")
    close(b.folds_rpm, j["folds_rpm"], "folds_rpm")
    close(b.period_doublings_rpm, j["period_doublings_rpm"], "period_doublings_rpm")
    assert b.branch_point_rpm == j["branch_point_rpm"]
    assert b.point.tolist() == [p["point"] for p in pts]
    close(b.speed_rpm, [p["speed_rpm"] for p in pts], "speed_rpm")
    close(b.mesh_frequency_hz, [p["mesh_frequency_hz"] for p in pts], "mesh_frequency_hz")
    close(b.fundamental_hz, b.mesh_frequency_hz / b.subharmonic, "fundamental_hz")
    assert b.fold.tolist() == [p["fold"] for p in pts]
    assert b.point_order.tolist() == [p["order"] for p in pts]
    assert max(b.point_order) == b.order
    est = [p["error_estimate"] for p in pts]
    assert np.ma.getmaskarray(b.point_error_estimate).tolist() == [e is None for e in est]
    close(b.point_error_estimate.compressed(), [e for e in est if e is not None],
          "point_error_estimate")
    # every point has its stability here: nothing masked
    assert not np.ma.getmaskarray(b.stable).any()
    assert b.stable.tolist() == [p["stable"] for p in pts]
    close(b.max_floquet_multiplier.data, [p["max_floquet_multiplier"] for p in pts],
          "max_floquet_multiplier")
    close(b.dte_mean, [p["dte"]["mean"] for p in pts], "dte_mean")
    for i, p in enumerate(pts):
        d = p["dte"]
        close(b.dte_amplitude[i], padded(d["amplitude"], b.harmonics), f"dte_amplitude[{i}]")
        close(b.dte_phase[i], padded(d["phase"], b.harmonics), f"dte_phase[{i}]")
        close(b.dte[i].real, padded(d["cos"], b.harmonics), f"dte[{i}].real")
        close(-b.dte[i].imag, padded(d["sin"], b.harmonics), f"dte[{i}].imag")
    c = [p["contact"] for p in pts]
    for key in ("min_deflection", "drive_fraction", "separated_fraction", "back_fraction"):
        close(getattr(b, key), [x[key] for x in c], key)
    assert b.contact_loss.tolist() == [x["contact_loss"] for x in c]
    assert b.impact == [x["impact"] for x in c]


def test_branch_crosses_its_folds(branch_and_json):
    """What the range was chosen for, checked on the arrays themselves: the speed turns
    back at every point flagged as a fold, the response jumps there (the stability
    changes across a fold), and the teeth separate along the resonance."""
    b, _ = branch_and_json
    assert b.complete and len(b.folds_rpm) == 2
    folds = np.flatnonzero(b.fold)
    assert len(folds) == len(b.folds_rpm)
    close(b.speed_rpm[folds], b.folds_rpm, "folds at the flagged points")
    s = b.speed_rpm
    for i in folds:
        assert 0 < i < len(s) - 1
        assert (s[i] - s[i - 1]) * (s[i + 1] - s[i]) <= 0, f"no turn at point {i}"
        assert b.stable[i - 1] != b.stable[i + 1], f"stability unchanged across fold {i}"
    assert s.min() < FROM  # the lower fold lies beyond the start, on the way back
    assert b.contact_loss.any() and b.separated_fraction.max() > 0
    # the three flanks' shares cover the period (sums of interval lengths: round-off)
    total = b.drive_fraction + b.separated_fraction + b.back_fraction
    np.testing.assert_allclose(total, 1.0, rtol=0.0, atol=1e-12)
    np.testing.assert_array_equal(b.contact_loss, b.min_deflection < 0)


@pytest.mark.parametrize("kw,flags", [
    ({"harmonics": 5}, ["--harmonics", "5"]),
    # the shooting continuation, the reference branch
    ({"method": "time", "order": 8}, ["--method", "time", "--order", "8"]),
], ids=["galerkin", "time"])
def test_branch_equals_cli_csv(cli, backlash, backlash_path, kw, flags):
    text = cli.run("continue", backlash_path, "--from", FROM, "--to", TO, "--quiet", *flags)
    table = list(csv.DictReader(io.StringIO(text)))
    b = backlash.continuation(FROM, TO, **kw)
    assert len(b) == len(table)
    h = b.harmonics
    assert sum(c.startswith("dte_amp_") for c in table[0]) == h == min(8, kw.get("harmonics", 8))
    col = lambda c: [float(r[c]) for r in table]  # noqa: E731
    assert b.point.tolist() == [int(r["point"]) for r in table]
    for name, c in (("speed_rpm", "speed_rpm"), ("mesh_frequency_hz", "mesh_hz"),
                    ("dte_mean", "dte_mean"), ("min_deflection", "min_deflection"),
                    ("drive_fraction", "drive_fraction"),
                    ("separated_fraction", "separated_fraction"),
                    ("back_fraction", "back_fraction")):
        close(getattr(b, name), col(c), name)
    for q in range(1, h + 1):
        close(b.dte_amplitude[:, q - 1], col(f"dte_amp_{q}"), f"dte_amp_{q}")
    assert b.fold.tolist() == [r["fold"] == "1" for r in table]
    known = [r["stable"] != "" for r in table]
    assert (~np.ma.getmaskarray(b.stable)).tolist() == known
    assert (~np.ma.getmaskarray(b.max_floquet_multiplier)).tolist() == known
    for i, r in enumerate(table):
        if known[i]:
            assert bool(b.stable[i]) == (r["stable"] == "1")
            close(b.max_floquet_multiplier[i], float(r["max_floquet_multiplier"]), f"μ[{i}]")
    assert b.method == kw.get("method", "galerkin")


def test_branch_shapes(branch_and_json):
    b, _ = branch_and_json
    p, h = len(b), b.harmonics
    for name in ("speed_rpm", "mesh_frequency_hz", "fundamental_hz", "dte_mean",
                 "min_deflection", "drive_fraction", "separated_fraction", "back_fraction",
                 "folds_rpm", "period_doublings_rpm"):
        arr = getattr(b, name)
        assert arr.dtype == np.float64 and arr.ndim == 1, name
    for name in ("fold", "contact_loss"):
        assert getattr(b, name).dtype == np.bool_ and getattr(b, name).shape == (p,)
    assert b.point.dtype == np.int64
    assert isinstance(b.stable, np.ma.MaskedArray) and b.stable.dtype == np.bool_
    assert isinstance(b.max_floquet_multiplier, np.ma.MaskedArray)
    assert b.max_floquet_multiplier.dtype == np.float64
    assert b.dte.shape == (p, h) and b.dte.dtype == np.complex128
    assert b.dte_amplitude.shape == b.dte_phase.shape == (p, h)
    # |A − iB| by numpy against the library's sqrt(A² + B²): equal to an ulp or two
    np.testing.assert_allclose(np.abs(b.dte), b.dte_amplitude, rtol=1e-15, atol=0.0)
    assert "Branch(points=" in repr(b)


def test_progress_sees_the_way_and_can_stop_it(backlash):
    seen = []
    backlash.continuation(FROM, 12500.0, harmonics=2, progress=seen.append)
    assert seen and all(0.0 <= f <= 1.0 for f in seen) and seen[-1] == 1.0

    class Stop(Exception):
        pass

    calls = []

    def stop_after_three(f):
        calls.append(f)
        if len(calls) == 3:
            raise Stop

    with pytest.raises(Stop):
        backlash.continuation(FROM, TO, progress=stop_after_three)
    assert len(calls) == 3


@pytest.mark.parametrize("call,key", [
    (lambda c, lin: lin.continuation(FROM, TO), "contact.model"),
    (lambda c, lin: c.continuation(-5.0, TO), "from_rpm"),
    (lambda c, lin: c.continuation(FROM, float("inf")), "to_rpm"),
    (lambda c, lin: c.continuation(FROM, FROM), "to_rpm"),
    (lambda c, lin: c.continuation(FROM, TO, harmonics=0), "harmonics"),
    (lambda c, lin: c.continuation(FROM, TO, max_points=1), "max_points"),
    (lambda c, lin: c.continuation(FROM, TO, max_points=-2), "max_points"),
    (lambda c, lin: c.continuation(FROM, TO, method="collocation", order=8),
     "solver.method"),
    (lambda c, lin: c.continuation(FROM, TO, method="time"), "solver.order"),
    (lambda c, lin: c.continuation(FROM, TO, order=0), "solver.order"),
    (lambda c, lin: c.continuation(FROM, TO, subharmonic=0), "solver.subharmonic"),
], ids=["linear", "from", "to-inf", "same", "harmonics", "max-points", "max-points-negative",
        "method", "time-auto", "order", "subharmonic"])
def test_continuation_errors_name_the_key(backlash, nasa, call, key):
    with pytest.raises(gearhbm.CaseError) as e:
        call(backlash, nasa)
    assert e.value.key == key, str(e.value)
    assert key in str(e.value)


def test_point_limit_ends_the_branch_as_the_cli_does(cli, backlash, backlash_path):
    b = backlash.continuation(FROM, TO, order=16, max_points=5)
    j = cli.json("continue", backlash_path, "--from", FROM, "--to", TO, "--order", 16,
                 "--max-points", 5, "--quiet")
    assert len(b) == len(j["points"]) == 5
    assert (b.complete, b.end) == (False, "point_limit") == (j["complete"], j["end"])
    close(b.speed_rpm, [p["speed_rpm"] for p in j["points"]], "speed_rpm")
