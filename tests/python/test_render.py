"""crossray.load_scene, trace and raster (docs/python.md) against the command's EXRs and a
closed-form scene."""
import os
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import crossray

# The shipped scene rendered by both the module and the command, small and quick.
SETTINGS = {"width": 48, "height": 36, "spp": 4, "seed": 7, "max_depth": 3}
CLI_SETTINGS = ["--width", "48", "--height", "36", "--spp", "4", "--seed", "7", "--max-depth", "3"]


def bits(array):
    """The array's float bits, so NaN and -0 compare as the bytes a file holds."""
    return np.ascontiguousarray(array).view(np.uint32)


def assert_same_frame(render, image):
    assert image.width == render.width and image.height == render.height
    assert np.array_equal(bits(render.beauty), bits(image.beauty))
    assert np.array_equal(bits(render.depth), bits(image.depth))
    assert np.array_equal(bits(render.normal), bits(image.normal))
    assert np.array_equal(bits(render.albedo), bits(image.albedo))
    assert np.array_equal(render.id, image.id)


def test_trace_equals_the_commands_exr_bit_for_bit(source_dir, cli, tmp_path):
    scene = source_dir / "scenes" / "three_spheres.yaml"
    exr = tmp_path / "trace.exr"
    cli("trace", scene, "-o", exr, "--quiet", *CLI_SETTINGS)
    render = crossray.trace(scene, **SETTINGS)
    assert render.pipeline == "trace"
    assert render.beauty.shape == (36, 48, 4) and render.beauty.dtype == np.float32
    assert render.depth.shape == (36, 48) and render.depth.dtype == np.float32
    assert render.normal.shape == (36, 48, 3) and render.albedo.shape == (36, 48, 3)
    assert render.id.shape == (36, 48) and render.id.dtype == np.uint32
    assert render.stats["spp"] == 4 and render.stats["seed"] == 7
    assert render.stats["max_depth"] == 3
    assert_same_frame(render, crossray.read_image(exr))
    # The image does not depend on the thread count or the tile size.
    single = crossray.trace(crossray.load_scene(scene), threads=1, tile_size=7, **SETTINGS)
    assert np.array_equal(bits(single.beauty), bits(render.beauty))


def test_raster_equals_the_commands_exr_bit_for_bit(source_dir, cli, tmp_path):
    scene = source_dir / "scenes" / "three_spheres.yaml"
    exr = tmp_path / "raster.exr"
    cli("raster", scene, "-o", exr, "--quiet", "--width", "48", "--height", "36",
        "--shadows", "off")
    render = crossray.raster(scene, width=48, height=36, shadows=False)
    assert render.pipeline == "raster"
    assert render.beauty.shape == (36, 48, 4) and render.beauty.dtype == np.float32
    assert render.stats["samples"] == 1 and render.stats["shadows"] is False
    assert_same_frame(render, crossray.read_image(exr))


def test_closed_form_pixels(lit_plane):
    render = crossray.trace(lit_plane)
    assert render.beauty.shape == (6, 8, 4)
    # D C (N.L) = 0.5 (0.8, 0.4, 0.2) 1, computed in double and rounded once to float: the
    # nearest floats, within float's half ulp (6e-8 relative); 1e-7 allows for that rounding.
    expected = np.broadcast_to(np.float32([0.4, 0.2, 0.1, 1.0]), (6, 8, 4))
    np.testing.assert_allclose(render.beauty, expected, rtol=1e-7, atol=0)
    np.testing.assert_allclose(render.depth, 5.0, rtol=1e-7, atol=0)  # eye 5 above the plane
    assert np.array_equal(render.normal, np.broadcast_to(np.float32([0, 0, 1]), (6, 8, 3)))
    assert np.array_equal(render.albedo, np.full((6, 8, 3), 0.5, np.float32))
    assert np.array_equal(render.id, np.ones((6, 8), np.uint32))  # object 0 -> id 1


def test_raster_pixels_match_trace_within_stage_1s_tolerance(lit_plane):
    traced = crossray.trace(lit_plane, max_depth=0)
    rastered = crossray.raster(lit_plane)
    assert rastered.beauty.shape == (6, 8, 4) and rastered.beauty.dtype == np.float32
    # docs/comparison.md, stage 1: RGB off silhouettes within 1e-3 (float shading in GL);
    # the plane covers the image, so every pixel is off silhouettes.
    np.testing.assert_allclose(rastered.beauty[3, 4], traced.beauty[3, 4], rtol=0, atol=1e-3)
    np.testing.assert_allclose(rastered.beauty, traced.beauty, rtol=0, atol=1e-3)
    assert np.array_equal(rastered.id, traced.id)


def test_scene_properties_and_overrides(lit_plane):
    scene = crossray.load_scene(lit_plane)
    assert (scene.width, scene.height, scene.spp, scene.seed) == (8, 6, 1, 0)
    assert scene.max_depth == 5 and scene.shadows is False
    assert scene.object_names == ["floor"] and scene.path == str(lit_plane)
    render = crossray.trace(scene, width=4, height=2, spp=9, seed=3, shadows=True)
    assert render.beauty.shape == (2, 4, 4) and (render.width, render.height) == (4, 2)
    assert render.stats["spp"] == 9 and render.stats["seed"] == 3
    assert render.stats["shadows"] is True
    assert render.stats["rays"]["primary"] == 2 * 4 * 9
    # Overrides apply to a copy: the loaded scene is unchanged.
    assert (scene.width, scene.height, scene.spp, scene.shadows) == (8, 6, 1, False)


def test_gltf_file(source_dir):
    path = source_dir / "scenes" / "models" / "normal_tiles.gltf"
    scene = crossray.load_scene(path, gltf_scene=0)
    render = crossray.trace(scene, width=16, height=12)
    assert render.beauty.shape == (12, 16, 4)
    assert render.id.max() >= 1  # the model is in view


def test_render_releases_the_gil(source_dir):
    scene = crossray.load_scene(source_dir / "scenes" / "three_spheres.yaml")
    worker = threading.Thread(
        target=crossray.trace, args=(scene,), kwargs={"width": 160, "height": 120, "spp": 4})
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
        time.sleep(0.001)
    # Holding the GIL, the render would stop this loop for its whole length (some 0.1 s or
    # more on any machine: tens of ticks); released, the loop runs on beside it.
    assert ticks > 20


def test_osmesa_loads_only_for_raster(lit_plane):
    # A fresh interpreter: the module does not link OSMesa; raster() opens the raster module.
    script = f"""
import crossray
def osmesa():
    return "libOSMesa" in open("/proc/self/maps").read()
crossray.trace({str(lit_plane)!r})
print(osmesa())
crossray.raster({str(lit_plane)!r})
print(osmesa())
"""
    env = dict(os.environ, PYTHONPATH=os.path.dirname(crossray.__file__))
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env,
                          check=True)
    assert done.stdout.split() == ["False", "True"]
