"""A case pickles as its self-contained TOML and comes back as the same case."""

import copy
import pickle

import numpy as np

import gearhbm


def test_pickle_round_trip(nasa):
    c = nasa.replace(torque_pinion=40.0, friction_coefficient=0.06)
    for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(c, protocol=protocol))
        assert isinstance(back, gearhbm.Case)
        assert back == c and back.to_toml() == c.to_toml()
        assert back.origin == c.origin
    back = pickle.loads(pickle.dumps(c))
    np.testing.assert_array_equal(back.solve(2500.0).dte.cos, c.solve(2500.0).dte.cos)


def test_pickle_of_a_case_built_from_csv_tables(tmp_path, nasa):
    """A stiffness table read from a CSV file travels inline: the pickle alone is the
    case, also where the file is not."""
    d = nasa.to_dict()
    st = d["mesh"]["stiffness"]
    (tmp_path / "k.csv").write_text(
        "rho,k\n" + "".join(f"{r!r},{k!r}\n" for r, k in zip(st["rho"], st["k"]))
    )
    d["mesh"]["stiffness"] = {"kind": "profile", "file": "k.csv"}
    c = gearhbm.Case.from_dict(d, base=tmp_path)
    (tmp_path / "k.csv").unlink()
    back = pickle.loads(pickle.dumps(c))
    assert back == c
    np.testing.assert_array_equal(back.solve(1200.0).dte.cos, nasa.solve(1200.0).dte.cos)


def test_copies_are_the_same_immutable_case(nasa):
    assert copy.copy(nasa) is nasa and copy.deepcopy(nasa) is nasa
