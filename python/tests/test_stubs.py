"""The type stubs (gearhbm/_gearhbm.pyi) agree with the extension module: every name,
signature and class as mypy's stubtest sees them at run time."""

import subprocess
import sys

import pytest


def test_stubs_match_the_module():
    pytest.importorskip("mypy")
    run = subprocess.run([sys.executable, "-m", "mypy.stubtest", "gearhbm._gearhbm"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
