"""Fixtures of the Python module's tests (run_pytest.py puts the built module on sys.path;
CTest sets CROSSRAY_EXECUTABLE, CROSSRAY_SOURCE_DIR and CROSSRAY_TEST_OUTPUT)."""
import json
import os
import pathlib
import subprocess

import pytest


@pytest.fixture(scope="session")
def source_dir():
    return pathlib.Path(os.environ["CROSSRAY_SOURCE_DIR"])


@pytest.fixture(scope="session")
def cli():
    """Runs the crossray command; returns the completed process."""
    exe = os.environ["CROSSRAY_EXECUTABLE"]

    def run(*args, check=True):
        done = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"crossray {' '.join(map(str, args))} exited "
                                 f"{done.returncode}: {done.stderr}")
        return done

    return run


@pytest.fixture
def diff_json(cli):
    """`crossray diff --json A B OPTIONS` as a dict."""

    def run(a, b, *options):
        return json.loads(cli("diff", "--json", a, b, *options, check=False).stdout)

    return run


# The closed-form scene: an orthographic camera 5 above the plane z = 0 (normal +z), a
# directional light straight down with colour C, a Blinn-Phong material with diffuse D and no
# specular, no ambient. Every pixel is D C (N.L) = D C (7.6, book Lambert), Z = 5, N = +z,
# albedo D, id 1.
LIT_PLANE = """
camera: {projection: orthographic, eye: [0, 0, 5], look_at: [0, 0, 0], ortho_width: 2}
film: {width: 8, height: 6}
render: {shadows: false}
lights:
  - {type: directional, direction: [0, 0, -1], color: [0.8, 0.4, 0.2]}
materials:
  matte: {diffuse: 0.5}
objects:
  - {name: floor, shape: plane, material: matte}
"""


@pytest.fixture
def lit_plane(tmp_path):
    path = tmp_path / "lit_plane.yaml"
    path.write_text(LIT_PLANE)
    return path
