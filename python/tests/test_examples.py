"""The Python examples run (examples/python/): Fig. 4 writes its image and its peaks."""

import pathlib
import subprocess
import sys

import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def test_fig4_example(tmp_path):
    pytest.importorskip("matplotlib")
    script = EXAMPLES / "fig4.py"
    if not script.exists():
        pytest.skip("examples/python is not beside this package")
    out = tmp_path / "fig4.png"
    run = subprocess.run([sys.executable, str(script), str(out)], capture_output=True,
                         text=True, check=True)
    assert out.stat().st_size > 10_000
    peaks = [line for line in run.stdout.splitlines() if line.startswith("n = ")]
    assert len(peaks) == 4, run.stdout


def test_quick_start_of_the_docs_runs(monkeypatch):
    """The Quick start block of docs/python.md runs as written, from the repository root
    (its paths are relative to it), and its results are what its comments say."""
    repo = EXAMPLES.parents[1]
    doc = repo / "docs" / "python.md"
    if not doc.exists():
        pytest.skip("docs/ is not beside this package")
    text = doc.read_text().split("## Quick start", 1)[1]
    code = text.split("```python\n", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(repo)
    env = {}
    exec(compile(code, str(doc), "exec"), env)
    r, s, b = env["r"], env["s"], env["b"]
    # the comments' values (the error estimate to its two printed digits)
    assert (r.order, round(r.error_estimate, 6), r.stable) == (32, 4.0e-05, True)
    assert s.dte_amplitude.shape == (160, 4)
    assert [round(f, 1) for f in b.folds_rpm] == [13761.3, 9440.5]
    assert env["stiff"].solver["method"] == "collocation"
