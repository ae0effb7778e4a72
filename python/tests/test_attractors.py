"""`Case.attractors` is `gearhbm attractors`: the same census (both call the library's
`Case::attractors`; 1e-12 relative leaves room only for the decimal printing, as in
test_cli_equality.py), the starts' verdicts the same as the basins CSV, and the refusals
as CaseError naming the argument. The census itself is checked against the flow in the
Rust suite (gearhbm-core, contact::shooting::census_tests)."""

import csv
import io

import numpy as np
import pytest

import gearhbm
from test_cli_equality import close

RPM = 19000.0
GRID = 4


@pytest.fixture(scope="module")
def backlash_path(cases_dir):
    return cases_dir / "nasa-like-backlash.toml"


@pytest.fixture(scope="module")
def census(backlash_path):
    return gearhbm.Case.from_toml(backlash_path).attractors(RPM, grid=GRID)


def test_attractors_equal_the_command_line(cli, backlash_path, census, tmp_path):
    basins = tmp_path / "starts.csv"
    j = cli.json("attractors", backlash_path, "--speed-rpm", RPM, "--grid", GRID,
                 "--basins", basins)
    assert len(census) == len(j["attractors"]) >= 1
    assert census.unsettled == j["unsettled"] and census.failed == j["failed"]
    close(census.mesh_frequency_hz, j["mesh_frequency_hz"], "mesh frequency")
    for a, o in zip(census.orbits, j["attractors"]):
        assert a.period == o["period"] and a.starts == o["starts"]
        assert a.stable is True and o["stable"] is True
        close(a.share, o["share"], "share")
        close(a.max_floquet_multiplier, o["max_floquet_multiplier"], "multiplier")
        close(a.state[:, 0], [s["delta"] for s in o["state"]], "state delta")
        close(a.state[:, 1], [s["velocity"] for s in o["state"]], "state velocity")
        close(a.dte.amplitude, o["dte"]["amplitude"], "dte amplitude")
        assert a.contact.impact == o["contact"]["impact"]
        close(a.contact.separated_fraction, o["contact"]["separated_fraction"], "separated")
    rows = list(csv.DictReader(io.StringIO(basins.read_text())))
    assert len(rows) == GRID * GRID == census.starts.shape[0]
    close(census.starts[:, 0], [float(r["delta0_m"]) for r in rows], "start delta")
    close(census.starts[:, 1], [float(r["velocity0_m_s"]) for r in rows], "start rate")
    want = [int(r["attractor"]) if r["attractor"] else -1 for r in rows]
    np.testing.assert_array_equal(census.attractor, want)
    assert census.outcome == [r["outcome"] for r in rows]
    counts = np.bincount(census.attractor[census.attractor >= 0], minlength=len(census))
    np.testing.assert_array_equal(counts, [a.starts for a in census.orbits])


def test_attractor_shapes_and_units(census):
    s = GRID * GRID
    assert census.starts.shape == (s, 2) and census.attractor.shape == (s,)
    assert census.cycles.dtype == np.int64
    assert ((census.cycles > 0) == (census.attractor >= 0)).all()
    for a in census.orbits:
        assert a.state.shape == (a.period, 2)
        assert a.fundamental_hz == pytest.approx(census.mesh_frequency_hz / a.period)
        assert a.max_floquet_multiplier < 1.0
    assert "Attractors(" in repr(census) and "Attractor(" in repr(census.orbits[0])


def test_attractor_refusals(backlash_path, cases_dir):
    case = gearhbm.Case.from_toml(backlash_path)
    for kwargs, key in [
        ({"grid": 1}, "grid"),
        ({"max_period": 0}, "max_period"),
        ({"max_period": 9}, "max_period"),
        ({"max_cycles": 0}, "max_cycles"),
        ({"harmonics": 0}, "harmonics"),
        ({"delta": (2e-5, 1e-5)}, "delta"),
        ({"velocity": (float("nan"), 1.0)}, "velocity"),
    ]:
        with pytest.raises(gearhbm.CaseError) as info:
            case.attractors(RPM, **kwargs)
        assert info.value.key == key, (kwargs, str(info.value))
    with pytest.raises(gearhbm.CaseError) as info:
        case.attractors(-5.0)
    assert info.value.key == "speed_rpm"
    linear = gearhbm.Case.from_toml(cases_dir / "nasa-like.toml")
    with pytest.raises(gearhbm.CaseError) as info:
        linear.attractors(RPM)
    assert info.value.key == "contact.model"


def test_continuation_from_an_attractor_equals_the_command_line(cli, backlash_path, census):
    """`continuation(start=attractor)` is `continue --from-attractor K` on the same grid."""
    k = next(i for i, a in enumerate(census.orbits)
             if a.period == 2 and a.contact.impact == "double-sided")
    case = gearhbm.Case.from_toml(backlash_path)
    b = case.continuation(RPM, 16000.0, start=census.orbits[k], max_points=30)
    j = cli.json("continue", backlash_path, "--from", RPM, "--to", 16000, "--grid", GRID,
                 "--from-attractor", k, "--max-points", 30, "--quiet")
    assert b.subharmonic == j["subharmonic"] == 2
    assert len(b) == len(j["points"])
    close(b.speed_rpm, [p["speed_rpm"] for p in j["points"]], "speeds")
    close(b.folds_rpm, j["folds_rpm"], "folds")
    with pytest.raises(gearhbm.CaseError) as info:
        case.continuation(RPM + 1.0, 16000.0, start=census.orbits[k])
    assert info.value.key == "start"


# 1,600 starts: about 0.3 s on two cores, six poll intervals of 50 ms, so `progress` is
# called a few times and a stop lands mid-census; no machine follows them in 50 ms
BIG_GRID = 40


def test_progress_sees_the_starts_and_leaves_the_census_alone(backlash_path, census):
    case = gearhbm.Case.from_toml(backlash_path)
    seen = []
    with_progress = case.attractors(RPM, grid=GRID, progress=seen.append)
    assert [a.starts for a in with_progress.orbits] == [a.starts for a in census.orbits]
    np.testing.assert_array_equal(with_progress.attractor, census.attractor)
    seen = []
    case.attractors(RPM, grid=BIG_GRID, progress=seen.append)
    assert seen, "progress was never called"
    assert all(0.0 <= f <= 1.0 for f in seen) and seen == sorted(seen)


def test_an_exception_in_progress_stops_the_census(backlash_path):
    class Stop(Exception):
        pass

    calls = []

    def stop_at_once(f):
        calls.append(f)
        raise Stop

    with pytest.raises(Stop):
        gearhbm.Case.from_toml(backlash_path).attractors(
            RPM, grid=BIG_GRID, progress=stop_at_once)
    assert len(calls) == 1 and calls[0] < 1.0


def test_ctrl_c_stops_the_census(backlash_path):
    """Ctrl-C (here `_thread.interrupt_main`, the signal's effect) reaches the waiting
    main thread, which stops the census and raises KeyboardInterrupt. 3,600 starts take
    0.6 s or more; the interrupt comes after 50 ms. Were it seen only when the census
    returned, KeyboardInterrupt would still be raised, but `progress`, called on every
    poll until then, would have seen the census nearly done (past 0.9)."""
    import _thread
    import threading

    case = gearhbm.Case.from_toml(backlash_path)
    seen = []
    timer = threading.Timer(0.05, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            case.attractors(RPM, grid=60, progress=seen.append)
    finally:
        timer.cancel()
    assert all(f < 0.5 for f in seen), seen
