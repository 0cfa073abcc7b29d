"""Errors of the Python module (docs/python.md): the loader's messages, checked arguments."""
import numpy as np
import pytest

import crossray

BAD_SCENE = """camera: {eye: [0, 0, 5]}
objects:
  - shape: sphere
    radus: 1
"""


def test_missing_scene_file(tmp_path):
    missing = tmp_path / "missing.yaml"
    with pytest.raises(crossray.InputError, match="missing.yaml: scene file not found"):
        crossray.load_scene(missing)
    with pytest.raises(crossray.InputError, match="missing.yaml: scene file not found"):
        crossray.trace(str(missing))
    assert issubclass(crossray.InputError, ValueError)


def test_bad_scene_has_the_loaders_message(tmp_path, cli):
    path = tmp_path / "bad.yaml"
    path.write_text(BAD_SCENE)
    with pytest.raises(crossray.InputError) as caught:
        crossray.load_scene(path)
    message = str(caught.value)
    assert message == f"{path}:4:5: unknown key 'radus' in object; did you mean 'radius'?"
    # The very message the command prints.
    done = cli("trace", path, "-o", tmp_path / "bad.exr", check=False)
    assert done.returncode == 2
    assert done.stderr == f"crossray trace: error: {message}\n"
    with pytest.raises(crossray.InputError, match=r"bad\.yaml:4:5: unknown key 'radus'"):
        crossray.raster(path)


def test_unreadable_image(tmp_path):
    text = tmp_path / "not_an_image.exr"
    text.write_text("hello")
    with pytest.raises(crossray.InputError, match="not_an_image.exr"):
        crossray.read_image(text)
    with pytest.raises(crossray.InputError, match="not_an_image.exr"):
        crossray.compare(text, text)


def test_wrong_arrays():
    good = np.zeros((4, 4, 3), np.float32)
    with pytest.raises(ValueError, match=r"a has shape \(4, 4, 5\), expected \(H, W\) or "
                                         r"\(H, W, C\) with C in 1\.\.4"):
        crossray.compare(np.zeros((4, 4, 5), np.float32), good)
    with pytest.raises(ValueError, match=r"b has shape \(16,\)"):
        crossray.compare(good, np.zeros(16, np.float32))
    with pytest.raises(TypeError, match="b has dtype float64, expected float32"):
        crossray.compare(good, np.zeros((4, 4, 3)))
    with pytest.raises(ValueError, match=r"b\['Z'\] has shape \(4, 3\), the other channels "
                                         r"\(4, 4\)"):
        crossray.compare({"Z": np.zeros((4, 4), np.float32)},
                         {"Y": np.zeros((4, 4), np.float32), "Z": np.zeros((4, 3), np.float32)})
    with pytest.raises(TypeError, match="a must be a path, crossray.Image, crossray.Render"):
        crossray.compare(3, good)
    # Images of different sizes are a mismatch, as diff's exit code 3, not an error.
    result = crossray.compare(good, np.zeros((4, 5, 3), np.float32))
    assert result["status"] == "mismatch" and result["exitCode"] == 3 and "mismatch" in result


def test_bad_arguments(lit_plane, tmp_path):
    # Arguments are checked before the scene is loaded: a ValueError, not the missing file.
    with pytest.raises(ValueError, match="spp must be") as caught:
        crossray.trace(tmp_path / "missing.yaml", spp=0)
    assert not isinstance(caught.value, crossray.InputError)
    with pytest.raises(ValueError, match="give both width and height, or neither"):
        crossray.trace(lit_plane, width=4)
    with pytest.raises(ValueError, match=r"spp must be an integer in \[1, 65536\], got 0"):
        crossray.trace(lit_plane, spp=0)
    with pytest.raises(ValueError, match=r"spp must be an integer in \[1, 256\], got 300"):
        crossray.raster(lit_plane, spp=300)
    with pytest.raises(ValueError, match=r"max_depth must be an integer in \[0, 64\], got 65"):
        crossray.trace(lit_plane, max_depth=65)
    with pytest.raises(ValueError, match=r"width must be an integer in \[1, 32768\], got 0"):
        crossray.trace(lit_plane, width=0, height=4)
    with pytest.raises(ValueError, match="gltf_scene applies only to .gltf and .glb files"):
        crossray.load_scene(lit_plane, gltf_scene=0)
    with pytest.raises(TypeError, match="scene must be a path"):
        crossray.trace(42)
    good = np.zeros((2, 2), np.float32)
    with pytest.raises(ValueError, match="fail must be a number >= 0"):
        crossray.compare(good, good, fail=-1)
    with pytest.raises(ValueError, match="channels has an empty name"):
        crossray.compare(good, good, channels="R,,G")


def test_defines_are_the_commands_overrides(source_dir):
    scene = source_dir / "scenes" / "three_spheres.yaml"
    loaded = crossray.load_scene(scene, defines=["film.width=40", "film.height=30"])
    assert (loaded.width, loaded.height) == (40, 30)
    with pytest.raises(crossray.InputError) as caught:
        crossray.load_scene(scene, defines=["film.widht=3"])
    assert str(caught.value) == ("-D film.widht=3 (command line): unknown key 'widht' in film; "
                                 "did you mean 'width'?")
    with pytest.raises(ValueError, match="camera applies only to .gltf and .glb files"):
        crossray.load_scene(scene, camera="front")
