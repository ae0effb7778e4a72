"""Shared fixtures: the repository's example cases and the command-line binary whose
JSON and CSV the package must reproduce."""

import json
import os
import pathlib
import shutil
import subprocess

import pytest

import gearhbm

REPO = pathlib.Path(__file__).resolve().parents[2]
CASES = REPO / "examples" / "cases"
NASA = CASES / "nasa-like.toml"


@pytest.fixture(scope="session")
def cases_dir():
    if not NASA.exists():
        pytest.skip("the repository's examples/cases are not beside this package")
    return CASES


@pytest.fixture(scope="session")
def nasa(cases_dir):
    return gearhbm.Case.from_toml(NASA)


class Cli:
    """The `gearhbm` binary of this repository: $GEARHBM_BIN, else built with cargo."""

    def __init__(self, exe):
        self.exe = exe

    def run(self, *args):
        out = subprocess.run(
            [self.exe, *map(str, args)], capture_output=True, text=True
        )
        if out.returncode != 0:
            raise RuntimeError(f"gearhbm {' '.join(map(str, args))}: {out.stderr}")
        return out.stdout

    def json(self, *args):
        return json.loads(self.run(*args, "--format", "json"))


@pytest.fixture(scope="session")
def cli(cases_dir):
    exe = os.environ.get("GEARHBM_BIN")
    if not exe:
        if shutil.which("cargo") is None:
            pytest.skip("no cargo to build the gearhbm binary (set GEARHBM_BIN)")
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "--bin", "gearhbm"],
            cwd=REPO,
            check=True,
        )
        exe = str(REPO / "target" / "release" / "gearhbm")
    return Cli(exe)
