"""`Case.stability_map` is `gearhbm stability-map`: the same multipliers as its CSV
(1e-12 relative: both call the library's `Case::stability_map`, the CSV prints shortest
round-trip decimals), its tongues consistent with the map and with the closed-form
resonances `2 f_n / p`, its labels those of the plot, and its errors CaseError naming
the key."""

import csv
import io
import re

import numpy as np
import pytest

import gearhbm
from test_cli_equality import close

# 30 speeds × 3 damping ratios of the nasa-like case: the principal tongue 2f_n (about
# 32,000 rpm) and, undamped, the second-order one 2f_n/2 are on the grid
GRID = ["--from", 1000, "--to", 40000, "--steps", 30, "--param", "damping_ratio",
        "--values", "0:0.02:3"]
NEUTRAL = 1e-9  # gearhbm_case::NEUTRAL: how far above 1 a multiplier counts as unstable


@pytest.fixture(scope="module")
def map_and_csv(cli, cases_dir):
    path = cases_dir / "nasa-like.toml"
    table = list(csv.DictReader(io.StringIO(cli.run("stability-map", path, *GRID))))
    speeds = sorted({float(r["speed_rpm"]) for r in table})
    values = sorted({float(r["mesh.damping_ratio"]) for r in table})
    m = gearhbm.Case.from_toml(path).stability_map(speeds, "damping_ratio", values)
    return m, table


def test_map_equals_cli_csv(map_and_csv):
    m, table = map_and_csv
    assert isinstance(m, gearhbm.StabilityMap)
    assert m.key == "mesh.damping_ratio" and m.key in table[0]
    k, n = len(m.speed_rpm), len(m.values)
    assert m.shape == (n, k) == (3, 30) and len(table) == n * k
    assert m.max_floquet_multiplier.shape == m.sign.shape == (n, k)
    assert m.max_floquet_multiplier.dtype == np.float64 and m.sign.dtype == np.int8
    # row order of the CSV: the speeds of the first value, then of the next
    close(m.speed_rpm[np.tile(np.arange(k), n)], [float(r["speed_rpm"]) for r in table],
          "speed_rpm")
    close(np.repeat(m.values, k), [float(r[m.key]) for r in table], m.key)
    close(m.max_floquet_multiplier.ravel(),
          [float(r["max_floquet_multiplier"]) for r in table], "max_floquet_multiplier")


def test_tongues_partition_the_unstable_points(map_and_csv, nasa):
    m, _ = map_and_csv
    mu = m.max_floquet_multiplier
    unstable = {tuple(p) for p in np.argwhere(mu > 1 + NEUTRAL)}
    assert unstable, "the grid was chosen to cross instability tongues"
    seen = set()
    for t in m.tongues:
        assert isinstance(t, gearhbm.Tongue) and t.points.shape == (len(t), 2)
        pts = {tuple(p) for p in t.points.tolist()}
        assert not pts & seen
        seen |= pts
        i, j = t.points[:, 0], t.points[:, 1]
        assert t.peak == mu[i, j].max()
        assert t.rpm_range == (m.speed_rpm[j].min(), m.speed_rpm[j].max())
        assert t.value_range == (m.values[i].min(), m.values[i].max())
        assert t.peak_at[0] in m.values[i] and t.peak_at[1] in m.speed_rpm[j]
    assert seen == unstable
    # the SDOF natural frequency does not depend on the damping ratio
    assert (m.natural_hz == m.natural_hz[0]).all()
    # each label is the closed-form resonance: mesh frequency 2 f_n / p, speed 60 f / z_p
    z = nasa.pinion_teeth
    for t in m.tongues:
        assert t.label is not None and t.resonance_order is not None
        f_n = m.natural_hz[list(m.values).index(t.peak_at[0])]
        close(t.resonance_mesh_hz, 2 * f_n / t.resonance_order, "f_res")
        close(t.resonance_rpm, 60 * t.resonance_mesh_hz / z, "rpm_res")
        assert t.label == ("2f_n" if t.resonance_order == 1 else f"2f_n/{t.resonance_order}")
    principal = [t for t in m.tongues if t.resonance_order == 1]
    assert len(principal) == 1
    lo, hi = principal[0].rpm_range
    assert lo <= principal[0].resonance_rpm <= hi


def test_tongue_labels_are_the_plots(cli, cases_dir, map_and_csv, tmp_path):
    m, _ = map_and_csv
    svg = tmp_path / "map.svg"
    cli.run("stability-map", cases_dir / "nasa-like.toml", *GRID, "--plot", svg)
    # the tongue labels are the outlined texts of the figure (a label that would overlap
    # another is left out of the plot)
    drawn = re.findall(r'<text[^>]*paint-order="stroke"[^>]*>([^<]*)</text>', svg.read_text())
    assert drawn and set(drawn) <= {t.label for t in m.tongues}


def test_map_threads_and_shapes(nasa):
    speeds = np.linspace(5000, 35000, 7)
    a = nasa.stability_map(speeds, "mesh.friction_coefficient", [0.0, 0.1])
    b = nasa.stability_map(speeds, "friction_coefficient", np.array([0.0, 0.1]), threads=1)
    np.testing.assert_array_equal(a.max_floquet_multiplier, b.max_floquet_multiplier)
    assert a.key == b.key == "mesh.friction_coefficient"
    assert a.speed_rpm.shape == (7,) and a.values.shape == (2,) and a.natural_hz.shape == (2,)
    # f_n = sqrt(mean K / m_e)/(2π) with K(τ) the stiffness with the friction terms
    # (docs/model.md §3): without friction it is the modes' SDOF frequency, from the mean
    # of the pair stiffnesses alone; friction changes it
    close(a.natural_hz[0], nasa.replace(friction_coefficient=0.0).modes().sdof_hz, "f_n")
    assert a.natural_hz[1] != a.natural_hz[0]
    assert "StabilityMap(key=" in repr(a)


@pytest.mark.parametrize("kw,key", [
    ({"key": "bearings.stiffness_x"}, "bearings.stiffness_x"),
    ({"key": "mass_pinion"}, "pair.mass_pinion"),
    ({"key": "solver.order"}, "solver.order"),
    ({"key": "no_such_key"}, "no_such_key"),
    ({"key": "torque_pinion", "values": [50.0, 60.0]}, "load.torque_pinion"),
    ({"values": [0.01, float("nan")]}, "mesh.damping_ratio"),
    ({"speeds": [1000.0, -3.0]}, "speed_rpm"),
    ({"threads": 0}, "threads"),
], ids=lambda x: str(x))
def test_map_errors_name_the_key(nasa, kw, key):
    args = {"speeds": [1000.0, 2000.0], "key": "damping_ratio", "values": [0.01, 0.02]}
    args.update(kw)
    threads = args.pop("threads", None)
    with pytest.raises(gearhbm.CaseError) as e:
        nasa.stability_map(args["speeds"], args["key"], args["values"], threads=threads)
    assert e.value.key == key, str(e.value)
    assert key in str(e.value)
