"""The reference settings shared by tools/refs and tools/regression-test (docs/references.md).

One place says how a reference is rendered and how a fresh render is compared with it, so the
references and the regression suite cannot drift apart.
"""
import glob
import os

PIPELINES = ("trace", "raster")

# Film width of every reference; the height keeps the scene's aspect ratio. 160 pixels keeps
# the folder small (about 0.2-0.5 MB a file) and a render well under a second.
REFERENCE_WIDTH = 160
# The ray tracer's samples per pixel are the scene's, capped here: enough to exercise the
# stratified sampler and the box filter, cheap enough for the suite.
TRACE_SPP_CAP = 4
# The rasterizer at exactly the pixel centres (its default, stated for the record).
RASTER_SPP = 1

# Comparison thresholds, per pipeline, as `crossray diff` options (reference = image A).
#
# trace: the tracer is deterministic (bit-identical for any thread count), so the only
# difference between a float render and its half-float reference is the half rounding of the
# reference: round to nearest with an 11-bit significand, so |d| <= 2^-11 |x| for normal
# halves, and |d| <= 2^-25 (half the smallest subnormal step 2^-24) below 2^-14. A value fails
# only when it exceeds both, so nothing but a real change fails. Z and the object id are
# written as 32-bit floats and are compared exactly by the same rule (their d is 0).
HALF_RELATIVE = 2.0 ** -11
HALF_ABSOLUTE = 2.0 ** -25
THRESHOLDS = {
    "trace": ["--fail", repr(HALF_ABSOLUTE), "--failrelative", repr(HALF_RELATIVE),
              "--warn", repr(HALF_ABSOLUTE), "--warnrelative", repr(HALF_RELATIVE)],
    # raster: llvmpipe compiles the shaders with LLVM at run time; another Mesa or LLVM build
    # may contract or reorder float operations (a few float ulps, 2^-23 relative each) and
    # may place a silhouette or a shadow-map edge pixel differently. The warning thresholds
    # are the trace ones (so any change beyond half rounding is reported); the failure
    # thresholds allow 2^-8 relative on any value (far above float reordering, far below a
    # visible change of a shading term) and up to 0.1 % of the pixels (14 of 160x90) beyond
    # that, for edge pixels that flip.
    "raster": ["--fail", repr(HALF_ABSOLUTE), "--failrelative", repr(2.0 ** -8),
               "--failpercent", "0.1",
               "--warn", repr(HALF_ABSOLUTE), "--warnrelative", repr(HALF_RELATIVE)],
}


def repo_root():
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def scene_names(root):
    return sorted(os.path.splitext(os.path.basename(p))[0]
                  for p in glob.glob(os.path.join(root, "scenes", "*.yaml")))


def _film(scene_path):
    """The scene's film width, height and spp (read as text: the scenes are ours and flat)."""
    film, section = {}, None
    with open(scene_path, encoding="utf-8") as f:
        for line in f:
            text = line.split("#", 1)[0].rstrip()
            if not text:
                continue
            if not text.startswith(" "):
                section = text.rstrip(":").strip()
                continue
            if section == "film" and ":" in text and text.startswith("  ") and text[2] != " ":
                key, value = (s.strip() for s in text.split(":", 1))
                if key in ("width", "height", "spp"):
                    film[key] = int(value)
    for key, default in (("width", None), ("height", None), ("spp", 1)):
        if key not in film:
            if default is None:
                raise ValueError(f"{scene_path}: no film.{key}")
            film[key] = default
    return film


def render_args(root, scene, pipeline):
    """The crossray arguments (after the executable) of the reference render, minus -o."""
    scene_rel = os.path.join("scenes", scene + ".yaml")
    film = _film(os.path.join(root, scene_rel))
    height = max(1, round(film["height"] * REFERENCE_WIDTH / film["width"]))
    args = [pipeline, scene_rel, "--width", str(REFERENCE_WIDTH), "--height", str(height),
            "--quiet"]
    if pipeline == "trace":
        args += ["--spp", str(min(film["spp"], TRACE_SPP_CAP))]
    else:
        args += ["--spp", str(RASTER_SPP)]
    return args


def references(ref_dir, scene, pipeline):
    """The reference and its tagged alternates (<scene>-<pipeline>-<tag>.exr), primary first."""
    primary = os.path.join(ref_dir, f"{scene}-{pipeline}.exr")
    tagged = sorted(glob.glob(os.path.join(ref_dir, glob.escape(f"{scene}-{pipeline}-") + "*.exr")))
    return ([primary] if os.path.exists(primary) else []) + tagged
