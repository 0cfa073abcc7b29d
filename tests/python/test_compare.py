"""crossray.compare and read_image (docs/python.md) against `crossray diff --json`."""
import math

import numpy as np
import pytest

import crossray


def diff_values(diff):
    """diff --json's object with its null PSNRs as compare() returns them (math.inf)."""
    for stats in [diff["overall"], *diff["channels"]]:
        if stats["psnr"] is None:
            stats["psnr"] = math.inf
    return diff


@pytest.fixture(scope="module")
def exr_pair(tmp_path_factory, source_dir, cli):
    """Two traces of one scene that differ by their sampling (1 and 4 samples per pixel)."""
    folder = tmp_path_factory.mktemp("pair")
    scene = source_dir / "scenes" / "three_spheres.yaml"
    paths = [folder / f"spp{spp}.exr" for spp in (1, 4)]
    for spp, path in zip((1, 4), paths):
        cli("trace", scene, "-o", path, "--width", "40", "--height", "30", "--spp", spp, "--quiet")
    return paths


# Every verdict: all channels fail (Z is +inf where nothing was hit, a failure whatever the
# thresholds), the others by their thresholds.
@pytest.mark.parametrize("options", [
    {},
    {"fail": 0.05, "failpercent": 5, "warn": 0.01},
    {"fail": 0.01, "failrelative": 0.1, "allowfailures": 3, "warnpercent": 2, "hardwarn": 0.5},
    {"channels": ["R", "G", "B"], "hardfail": 0.2},
    {"channels": "R,G,B", "fail": 0.05, "failpercent": 50, "warn": 0.01},  # warning
    {"channels": "N", "fail": 2.0, "warn": 0.5},  # warning
    {"channels": "N", "fail": 2.0, "warn": 2.0},  # pass
])
def test_compare_returns_diff_jsons_metrics(exr_pair, diff_json, options):
    a, b = map(str, exr_pair)
    flags = []
    for key, value in options.items():
        flags += [f"--{key}", ",".join(value) if isinstance(value, list) else str(value)]
    assert crossray.compare(a, b, **options) == diff_values(diff_json(a, b, *flags))


def test_identical_images_pass_with_infinite_psnr(exr_pair, diff_json):
    a = str(exr_pair[0])
    result = crossray.compare(a, crossray.read_image(a))
    assert result["status"] == "pass" and result["exitCode"] == 0
    assert result["overall"]["maxAbsError"] == 0 and result["overall"]["psnr"] == math.inf
    assert diff_json(a, a)["overall"]["psnr"] is None  # JSON has no infinity


def test_compare_a_render_with_the_file_of_the_same_render(source_dir, cli, tmp_path):
    scene = source_dir / "scenes" / "three_spheres.yaml"
    exr = tmp_path / "t.exr"
    cli("trace", scene, "-o", exr, "--width", "32", "--height", "24", "--quiet")
    render = crossray.trace(scene, width=32, height=24)
    result = crossray.compare(render, exr, fail=0, warn=0)
    assert result["status"] == "pass" and result["overall"]["maxAbsError"] == 0
    # Every layer the EXR holds is compared: beauty and the four AOVs.
    assert [c["channel"] for c in result["channels"]] == [
        "R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "id"]
    assert result["imageA"] == "<trace render>" and result["imageB"] == str(exr)


def test_compare_arrays_closed_form():
    a = np.zeros((4, 5, 3), np.float32)
    b = a.copy()
    b[2, 3] = [0.0, 0.5, 0.0]
    result = crossray.compare(a, b)
    assert result["status"] == "failure" and result["exitCode"] == 2
    assert result["pixels"] == 20 and result["failPixels"] == 1 and result["failPercent"] == 5.0
    overall = result["overall"]
    assert overall["maxAbsError"] == 0.5
    assert (overall["maxX"], overall["maxY"], overall["maxChannel"]) == (3, 2, "G")
    # One error of 0.5 among 60 values: RMS = sqrt(0.25 / 60), PSNR = -20 log10(RMS).
    assert overall["rmsError"] == pytest.approx(math.sqrt(0.25 / 60), rel=1e-12)
    assert overall["psnr"] == pytest.approx(-20 * math.log10(math.sqrt(0.25 / 60)), rel=1e-12)
    assert [c["channel"] for c in result["channels"]] == ["R", "G", "B"]
    # Within the thresholds: a pass; one failing pixel allowed: a pass too.
    assert crossray.compare(a, b, fail=0.5, warn=0.5)["status"] == "pass"
    assert crossray.compare(a, b, allowfailures=1, failpercent=1, warn=1)["status"] == "pass"
    # Channel counts name the channels as a file's would.
    assert [c["channel"] for c in crossray.compare(a[..., 0], b[..., 0])["channels"]] == ["Y"]
    four = np.zeros((4, 5, 4), np.float32)
    assert [c["channel"] for c in crossray.compare(four, four)["channels"]] == list("RGBA")


def test_compare_dicts_of_channels():
    z = np.full((3, 3), 2.0, np.float32)
    z2 = z.copy()
    z2[0, 0] = np.inf
    result = crossray.compare({"Z": z}, {"Z": z2})
    # A non-finite value is a failure whatever the thresholds (docs/comparison.md).
    assert result["status"] == "failure"
    assert result["nonFiniteB"] == {"count": 1, "x": 0, "y": 0, "channel": "Z"}


def test_read_image(exr_pair, source_dir, cli, tmp_path):
    image = crossray.read_image(exr_pair[1])
    assert (image.width, image.height) == (40, 30)
    assert image.channels[:5] == ["R", "G", "B", "A", "Z"]
    assert image.beauty.shape == (30, 40, 4) and image.beauty.dtype == np.float32
    assert np.array_equal(image.layer(["R", "G", "B"]), image.beauty[..., :3])
    assert np.array_equal(image.channel("Z"), image.depth)
    assert image.id.dtype == np.uint32 and image.id.max() >= 1
    assert image.attributes["crossray:samples"] == 4
    # A PNG, read through the OIIO module: 8-bit values k as k / 255, within float rounding
    # (1e-4 of a step is far above it and far below the next value).
    png = tmp_path / "t.png"
    cli("trace", source_dir / "scenes" / "three_spheres.yaml", "-o", png, "--width", "8",
        "--height", "6", "--quiet")
    shown = crossray.read_image(png)
    assert shown.channels == ["R", "G", "B"] and shown.depth is None and shown.id is None
    values = shown.layer(["R", "G", "B"])
    assert values.shape == (6, 8, 3)
    steps = values.astype(np.float64) * 255
    assert np.all(np.abs(steps - np.round(steps)) < 1e-4) and steps.max() > 1
