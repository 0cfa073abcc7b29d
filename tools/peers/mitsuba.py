"""Mitsuba 3 as a peer: the scene through `crossray export --to mitsuba` (docs/export.md,
"Mitsuba 3"), rendered by Mitsuba's aov integrator (ids and depth at the pixel centres) and
its path tracer (the beauty image).

Mitsuba lives in the virtual environment tools/install-peers makes, PEERS_DIR/mitsuba-venv
(PEERS_DIR: $CROSSRAY_PEERS_DIR, default build/peers, where tools/install-peers and CMake's
CROSSRAY_PEERS_DIR put it). This module runs under any python3: it runs its Mitsuba part,
peers/mitsuba_render.py, with that environment's Python; a script that needs Mitsuba in its
own process (numpy on Mitsuba's images) calls run_in_venv() first.
"""
import functools
import os
import subprocess
import sys

from . import common

NAME = "mitsuba"
TITLE = "Mitsuba 3"
INSTALL_HINT = "Mitsuba 3 not installed (tools/install-peers installs it)"
TOOLS = os.path.dirname(common.HERE)

# Level 64 cuts a circle into 256 chords: the largest gap between a chord and its arc is
# r (1 - cos(pi/256)) = 7.5e-5 r. For the scenes' largest tessellated radius in view (some 60
# pixels at 160 wide) that moves a silhouette by under 0.005 pixel, so tessellated silhouettes
# flip only the rare pixel centre within that distance of the edge.
TESSELLATION = 64
# Relative depth, away from silhouettes (pixels whose 3 x 3 neighbourhood shows one object in
# both images): Mitsuba intersects in float (some 1e-6 of the distance); the chord gap of the
# tessellated shapes, 7.5e-5 r, seen at a glancing angle down to cos = 0.15 is 5e-4 r, and every
# object is farther than its radius from the eye. Measured: 6e-5 at most (ortho_ellipsoids).
DEPTH_TOLERANCE = 5e-4
# The exporter's label of each shape: <!-- object N (kind 'name') -->.
OBJECT_LINE = r"\s*<!-- object ([0-9]+) \([a-z_]+(?: '(.*)')?\) -->$"


def peers_dir():
    return os.environ.get("CROSSRAY_PEERS_DIR") or os.path.join(common.REPO, "build", "peers")


def python():
    """The virtual environment's Python."""
    return os.path.join(os.path.abspath(peers_dir()), "mitsuba-venv", "bin", "python")


@functools.lru_cache(maxsize=None)
def _missing(python_path):
    if not os.access(python_path, os.X_OK):
        return f"{INSTALL_HINT}: no {python_path}"
    # From tools/, as _render runs: "" on sys.path must not be tools/peers/ with this file.
    done = subprocess.run([python_path, "-c", "import mitsuba, numpy"], capture_output=True,
                          text=True, cwd=TOOLS)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        return f"{INSTALL_HINT}: {python_path} cannot import mitsuba: {lines[-1] if lines else ''}"
    return None


def missing():
    return _missing(python())


def in_venv():
    """Whether this process is the virtual environment's Python."""
    return os.path.realpath(sys.prefix) == os.path.realpath(os.path.dirname(
        os.path.dirname(python())))


def run_in_venv():
    """Returns None when this process is the virtual environment's Python; otherwise replaces
    the process by the same script run by it, or returns missing() when that cannot run."""
    if in_venv():
        return None
    why = missing()
    if why:
        return why
    sys.stdout.flush()
    os.execv(python(), [python(), os.path.abspath(sys.argv[0])] + sys.argv[1:])


def export(crossray, scene, xml, tessellation=None):
    """Exports `scene` to `xml` (its meshes as PLY files beside it); returns the exporter's
    warnings (one per approximation)."""
    command = [crossray, "export", scene, "--to", "mitsuba", "-o", xml]
    if tessellation is not None:
        command += ["--tessellation", str(tessellation)]
    return [line for line in common.run(command).splitlines() if "warning" in line]


def _render(what, xml, width, height, exr):
    """peers/mitsuba_render.py's command `what` in the virtual environment, run from tools/ so
    that `mitsuba` is Mitsuba's package, not this module."""
    common.run([python(), "-m", "peers.mitsuba_render", what, os.path.abspath(xml), str(width),
                str(height), os.path.abspath(exr)], cwd=TOOLS)
    return exr


def render_ids(crossray, scene, width, height, work, shown=False):
    """Mitsuba's ids and depths at the pixel centres (tools/peers/__init__.py), the scene
    exported at TESSELLATION, depth within DEPTH_TOLERANCE of crossray's."""
    xml = os.path.join(work, "mitsuba_ids.xml")
    export(crossray, scene, xml, TESSELLATION)
    exr = _render("ids", xml, width, height, os.path.join(work, "mitsuba_ids.exr"))
    ids = common.read_ids(exr, f"{TITLE} ids", lambda d: DEPTH_TOLERANCE * d, shown)
    return ids, common.object_names(xml, OBJECT_LINE)


def render_beauty(crossray, scene, width, height, work):
    """The scene as Mitsuba's path tracer renders it with the exported sampler (the film's
    samples per pixel), as a linear EXR for the report."""
    xml = os.path.join(work, "mitsuba.xml")
    export(crossray, scene, xml)
    return _render("beauty", xml, width, height, os.path.join(work, "mitsuba.exr"))
