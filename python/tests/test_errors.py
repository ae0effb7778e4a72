"""Every refusal is a `gearhbm.CaseError` (a `ValueError`) whose message is the
library's and whose `.key` names the case-file key or argument, where there is one."""

import numpy as np
import pytest

import gearhbm
from conftest import NASA


def refused(f, key, *words):
    with pytest.raises(gearhbm.CaseError) as info:
        f()
    e = info.value
    assert isinstance(e, ValueError)
    assert e.key == key, str(e)
    for w in ((key,) if key else ()) + words:
        assert w in str(e), (w, str(e))
    return e


def without(d, section):
    d = dict(d)
    del d[section]
    return d


def with_value(d, section, key, value):
    d = dict(d)
    d[section] = dict(d[section], **{key: value})
    return d


def test_class():
    assert issubclass(gearhbm.CaseError, ValueError)
    assert gearhbm.CaseError("raised by hand").key is None


# -- reading and building cases ---------------------------------------------------------

def test_missing_file():
    refused(lambda: gearhbm.Case.from_toml("no/such/case.toml"), None,
            "cannot read case file", "no/such/case.toml")


def test_toml_syntax():
    refused(lambda: gearhbm.Case.from_toml("[pair\nx = 1\n"), None, "line 1")


def test_unknown_key_in_text(nasa):
    text = nasa.to_toml().replace("[load]\n", "[load]\nno_such_key = 1\n")
    refused(lambda: gearhbm.Case.from_toml(text), None, "no_such_key")


def test_invalid_value_in_text(nasa):
    text = nasa.to_toml().replace("inertia_pinion = 0.0002", "inertia_pinion = -0.0002")
    assert text != nasa.to_toml()
    refused(lambda: gearhbm.Case.from_toml(text), "pair.inertia_pinion", "positive")


@pytest.mark.parametrize("value", [object(), None, {1, 2}, 2**70])
def test_dict_value_that_toml_cannot_hold(nasa, value):
    d = with_value(nasa.to_dict(), "load", "torque_pinion", value)
    refused(lambda: gearhbm.Case.from_dict(d), "load.torque_pinion")


def test_dict_without_a_section(nasa):
    refused(lambda: gearhbm.Case.from_dict(without(nasa.to_dict(), "pair")), None,
            "pair")


def test_dict_with_a_key_that_is_not_a_string(nasa):
    d = nasa.to_dict()
    d[3] = 1.0
    refused(lambda: gearhbm.Case.from_dict(d), None, "strings")


def test_dict_with_bearings_but_no_masses(nasa):
    d = nasa.to_dict()
    d["pair"] = {k: v for k, v in d["pair"].items() if k != "mass_pinion"}
    refused(lambda: gearhbm.Case.from_dict(d), "bearings", "pair.mass_pinion")


# -- changed copies ---------------------------------------------------------------------

def test_replace_unknown_name(nasa):
    refused(lambda: nasa.replace(no_such_key=1.0), "no_such_key", "unknown")


def test_replace_ambiguous_name(nasa):
    refused(lambda: nasa.replace(damping_ratio=0.1), "damping_ratio",
            "mesh.damping_ratio", "bearings.damping_ratio")


def test_replace_out_of_domain(nasa):
    refused(lambda: nasa.replace(friction_coefficient=-0.1), "mesh.friction_coefficient")


def test_replace_unknown_dotted_key(nasa):
    # the parser names it; `.key` is the changed key that it refused
    refused(lambda: nasa.replace({"mesh.no_such_key": 1.0}, torque_pinion=50.0),
            "mesh.no_such_key")


def test_replace_ill_typed(nasa):
    refused(lambda: nasa.replace(torque_pinion=50.0, friction_coefficient="rough"),
            "mesh.friction_coefficient")


def test_replace_fractional_integer_key(nasa):
    refused(lambda: nasa.replace(order=1.5), "solver.order", "integer")


def test_replace_into_a_number(nasa):
    refused(lambda: nasa.replace({"load.torque_pinion.x": 1.0}), "load.torque_pinion",
            "not a section")


def test_replace_contact_without_backlash(nasa):
    refused(lambda: nasa.replace({"contact.model": "backlash"}), "contact.backlash")


def test_at_torque_negative(nasa):
    refused(lambda: nasa.at_torque(-1.0), "load.torque_pinion")


def test_names():
    refused(lambda: gearhbm.resolve_key("nonsense"), "nonsense")


def test_get_unknown(nasa):
    refused(lambda: nasa.get("nonsense"), "nonsense")


# -- solving ----------------------------------------------------------------------------

@pytest.mark.parametrize("rpm", [-1.0, 0.0, float("nan"), float("inf")])
def test_bad_speed(nasa, rpm):
    refused(lambda: nasa.solve(rpm), "speed_rpm")
    refused(lambda: nasa.sweep([1000.0, rpm]), "speed_rpm")


def test_no_speed(nasa):
    d = nasa.to_dict()
    d["load"] = {k: v for k, v in d["load"].items() if k != "speed_rpm"}
    refused(lambda: gearhbm.Case.from_dict(d).solve(), "load.speed_rpm")


SOLVER_REFUSALS = [
    (dict(method="bogus"), "solver.method"),
    (dict(order=0), "solver.order"),
    (dict(order=-2), "solver.order"),
    (dict(order="x"), "solver.order"),
    (dict(order=2.5), "solver.order"),
    (dict(order=[3]), "solver.order"),
    (dict(coefficients="bogus"), "solver.coefficients"),
    (dict(points=-1), "solver.points"),
    (dict(method="collocation", order=8, points=3), "solver.points"),
    (dict(subharmonic=0), "solver.subharmonic"),
    (dict(tolerance=0.0), "solver.tolerance"),
    (dict(max_order=3), "solver.max_order"),
    (dict(method="time"), "solver.order"),
    (dict(method="fixed", order=20), "solver.order"),
    (dict(model="bogus"), "model"),
    (dict(model="6dof"), "solver.method"),
]


@pytest.mark.parametrize("kw,key", SOLVER_REFUSALS, ids=lambda x: str(x))
def test_solver_keywords(nasa, kw, key):
    refused(lambda: nasa.solve(1000.0, **kw), key)
    refused(lambda: nasa.sweep([1000.0], **kw), key)


def test_sixdof_without_bearings(nasa):
    d = without(nasa.to_dict(), "bearings")
    case = gearhbm.Case.from_dict(d)
    refused(lambda: case.solve(1000.0, model="6dof", method="time", order=8), "bearings")


@pytest.mark.parametrize("kw,key", [
    (dict(harmonics=0), "harmonics"),
    (dict(harmonics=-1), "harmonics"),
    (dict(threads=0), "threads"),
    (dict(threads=-3), "threads"),
])
def test_sweep_keywords(nasa, kw, key):
    refused(lambda: nasa.sweep(np.array([1000.0]), **kw), key)


@pytest.mark.parametrize("kw,key", [
    (dict(orders=0), "orders"),
    (dict(orders=-1), "orders"),
    (dict(margin=1.0), "margin"),
    (dict(margin=-0.1), "margin"),
    (dict(margin=float("nan")), "margin"),
])
def test_critical_speed_arguments(nasa, kw, key):
    refused(lambda: nasa.critical_speeds(**kw), key)


def test_python_types_stay_type_errors(nasa):
    """A speed that is not a number is a Python `TypeError`, as for any function."""
    with pytest.raises(TypeError):
        nasa.solve("fast")


def test_unknown_keyword_is_a_type_error(nasa):
    """A keyword the call does not take is a `TypeError`, as for any Python function."""
    with pytest.raises(TypeError, match="ordr"):
        nasa.solve(1000.0, ordr=5)
    with pytest.raises(TypeError, match="ordr"):
        nasa.sweep([1000.0], ordr=5)
