"""The robustness study of examples/python/robustness_study.py on its LocalCluster of
two worker processes (with the study's quiet Dask configuration): the variants travel
pickled, come back as arrays, and equal the same sweeps run here."""

import importlib.util
import pathlib
import sys

import numpy as np
import pytest

distributed = pytest.importorskip("dask.distributed")

STUDY = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python" / "robustness_study.py"


@pytest.fixture(scope="module")
def study():
    if not STUDY.exists():
        pytest.skip("examples/python is not beside this package")
    spec = importlib.util.spec_from_file_location("robustness_study", STUDY)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    yield module
    del sys.modules[spec.name]


def _profile_enabled():
    import dask

    return dask.config.get("distributed.worker.profile.enabled")


def test_study_on_a_local_cluster(study, nasa):
    params = study.draw(4, seed=7)
    cases = [study.variant(nasa, params, i) for i in range(4)]
    # the drawn values are in the cases
    assert cases[2].get("friction_coefficient") == params["friction_coefficient"][2]
    assert cases[1].get("mesh.static_error.e")[8] == pytest.approx(params["profile_error"][1])
    speeds = np.linspace(1000.0, 12000.0, 5)
    with study.local_cluster(2) as cluster:
        with distributed.Client(cluster) as client:
            # the worker processes run with the study's quiet configuration (no profiler)
            profiling = client.run(_profile_enabled)
            assert list(profiling.values()) == [False, False]
            # chunks of 3: two tasks of unequal size, gathered back in variant order
            amp, order, seconds = study.run_study(client, cases, speeds, harmonics=3,
                                                  chunk=3)
            workers = {w for w in client.scheduler_info()["workers"]}
    assert len(workers) == 2
    assert amp.shape == (4, 5, 3) and amp.dtype == np.float64
    assert order.shape == (4, 5) and order.dtype == np.int64
    assert seconds.shape == (4, 2) and np.all(seconds > 0)
    for i, c in enumerate(cases):
        np.testing.assert_array_equal(amp[i], c.sweep(speeds, harmonics=3).dte_amplitude)
    # the variants differ, so the study computed four different cases
    assert len({a.tobytes() for a in amp}) == 4
