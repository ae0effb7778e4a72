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
