"""Shared fixtures: the built command-line program and small case files."""

import os
import subprocess
from pathlib import Path

import pytest

GRID_CASE = """\
name: grid
pontoon:
  shape: rectangle
  length: 40.0
  beam: 12.0
  draft: 4.0
  freeboard: 2.0
  columns:
    - {shape: circle, x: 0.0, y: 5.0, diameter: 4.0}
deck:
  grid: [3, 8]
model:
  alpha: 1.1
  nu: table
waves:
  hs: 2.5
  tp: 6.0
# not the default pontoon: the constant coefficients (pontoon53's data are the default's)
hydro:
  wamit: none
"""


@pytest.fixture(scope="session")
def cli():
    """Runs the freeboard program (FREEBOARD_CLI); skips when it was not built."""
    path = os.environ.get("FREEBOARD_CLI")
    if not path or not Path(path).is_file():
        pytest.skip("FREEBOARD_CLI is not set to the built freeboard program")

    def run(*args, cwd=None):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True, cwd=cwd)
        assert done.returncode == 0, f"freeboard {' '.join(map(str, args))}: {done.stderr}"
        return done.stdout

    return run


@pytest.fixture
def grid_case(tmp_path):
    """A rectangular pontoon, a 3 x 8 grid with a column, nu from the memo's tables."""
    path = tmp_path / "grid.yml"
    path.write_text(GRID_CASE)
    return path
