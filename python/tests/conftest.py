"""Shared fixtures of the mgdriver Python tests (run by ctest as python.*; PYTHONPATH=build/python).
MGD_CLI: the mgdriver executable of the same build; MGD_SOURCE_DIR: the source tree."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("MGD_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = os.environ.get("MGD_CLI", str(SOURCE / "build" / "mgdriver"))
SCENES = sorted((SOURCE / "paths").glob("*.path"))
COPPER = SOURCE / "paths" / "copper_uniaxial_strain_1e3.path"

FAIL_TEXT = """Material "cu","Copper","MGEOSMaterial"
  C0 3933
  S1 1.5
  gamma0 1.99
  rho 8.96
  G 0
  Cv 385
Done
Path
  Output every
  Ramp 1e-3 F11 1.2
  Ramp 1e-3 F11 3
Done
"""


def run_cli(*args, cwd=None):
    return subprocess.run([CLI, *map(str, args)], cwd=cwd, capture_output=True, text=True)


@pytest.fixture
def copper_text():
    return COPPER.read_text()
