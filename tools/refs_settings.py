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

# Comparison thresholds (docs/references.md, "Thresholds and why"), per pipeline and layer, as
# `crossray diff` options (reference = image A). A value fails when it exceeds both the
# absolute and the relative threshold; a render matches a reference when every layer passes.
#
# trace: the tracer is deterministic on one machine (bit-identical for any thread count), and
# the references are half float (colour, albedo, normals) or 32-bit float (Z, id). Measured on
# one machine under every Embree ISA and both glibc libm builds (tools/measure-portability,
# the table in docs/references.md), renders of the same scene differ by at most 4.3e-6 in any
# colour, albedo or normal value, 2.9e-6 in Z (at most 2^-20 of it), never in id; a reference
# made on an AVX-512 machine differs from this AVX2 machine's render by half rounding alone.
# - colour, albedo, normals: half rounding is |d| <= 2^-11 |x| exactly at the bottom of each
#   binade, so a render one float ulp away from the reference's source value can land just
#   past 2^-11. The threshold is one half-float step, 2^-10 |x| (half rounding plus as much
#   again for the machine), with an absolute floor of 2^-16 for values near 0 (normal
#   components, dark channels): 3.6 x the largest machine difference measured. A light 1 %
#   brighter (1e-2 relative) or a flipped normal map fails by far.
# - Z: 32-bit float on both sides: 2^-18 relative (4 x the largest measured, about 32 float
#   ulps), so a camera moved by 1e-4 at a distance under 26 fails.
# - id: integers, compared exactly.
HALF_RELATIVE = 2.0 ** -11
HALF_ABSOLUTE = 2.0 ** -25
_HALF_WARNING = ["--warn", repr(HALF_ABSOLUTE), "--warnrelative", repr(HALF_RELATIVE)]
_TRACE_VALUES = ["--fail", repr(2.0 ** -16), "--failrelative", repr(2.0 ** -10)] + _HALF_WARNING
COMPARISONS = {
    "trace": [
        ("colour, albedo, normals", "R,G,B,A,albedo,N", _TRACE_VALUES),
        ("depth", "Z", ["--fail", "0", "--failrelative", repr(2.0 ** -18),
                        "--warn", "0", "--warnrelative", repr(2.0 ** -20)]),
        ("id", "id", ["--fail", "0", "--warn", "0"]),
    ],
    # raster: llvmpipe compiles the shaders with LLVM at run time; another Mesa or LLVM build
    # may contract or reorder float operations (a few float ulps, 2^-23 relative each) and
    # may place a silhouette or a shadow-map edge pixel differently. glibc's libm builds do not
    # change it (measured: bit-identical). The warning thresholds are half rounding (so any
    # change beyond it is reported); the failure thresholds allow 2^-8 relative on any value
    # (far above float reordering, far below a visible change of a shading term) and up to
    # 0.1 % of the pixels (14 of 160x90) beyond that, for edge pixels that flip.
    "raster": [
        ("all layers", None, ["--fail", repr(HALF_ABSOLUTE), "--failrelative", repr(2.0 ** -8),
                              "--failpercent", "0.1"] + _HALF_WARNING),
    ],
}


def comparisons(pipeline):
    """The regression comparison of a pipeline: (label, channels or None for all, crossray diff
    thresholds) groups; a render matches a reference when every group passes."""
    return COMPARISONS[pipeline]


def compare(crossray, root, reference, render, pipeline):
    """Compares RENDER with REFERENCE group by group. Returns (exit code, groups): the worst
    `crossray diff` exit code (0 pass, 1 warning, 2 failure, 3 mismatch, 4 file error) and per
    group (label, exit code, the diff's JSON or None, its stderr)."""
    import json
    import subprocess
    worst, groups = 0, []
    for label, channels, args in comparisons(pipeline):
        command = [crossray, "diff", reference, render, *args, "--json"]
        if channels:
            command += ["--channels", channels]
        d = subprocess.run(command, cwd=root, capture_output=True, text=True)
        try:
            j = json.loads(d.stdout)
        except json.JSONDecodeError:
            j = None
        groups.append((label, d.returncode, j, d.stderr.strip()))
        worst = max(worst, d.returncode) if d.returncode in (0, 1, 2, 3, 4) else 4
    return worst, groups


# Machine dependence (docs/references.md, "Machine dependence"): ways for one machine to run
# crossray as another CPU would. Embree picks its kernels (SSE2 ... AVX-512) by CPU, and
# glibc's libm its FMA or SSE2 builds of exp, log, pow, sin, atan2 ...; crossray records both
# in every image (crossray:embreeIsa, crossray:libm). Each configuration: the environment
# that selects it, the pipelines it can change (the raster path does not use Embree), and the
# metadata values that prove the render really ran that way.
EMBREE_ISAS = ("sse2", "sse4.2", "avx", "avx2", "avx512")
# glibc 2.36's names (sysdeps/x86/cpu-tunables.c): without AVX2 and FMA, libm's ifuncs
# select the SSE2 builds.
LIBM_SSE2_TUNABLES = "glibc.cpu.hwcaps=-AVX2,-FMA"


def portability_configs():
    configs = {}
    for isa in EMBREE_ISAS:
        configs[f"embree-{isa}"] = {"env": {"CROSSRAY_EMBREE_CONFIG": f"isa={isa}"},
                                    "pipelines": ("trace",), "expect": {"embreeIsa": isa},
                                    "isa": isa}
    configs["libm-sse2"] = {"env": {"GLIBC_TUNABLES": LIBM_SSE2_TUNABLES},
                            "pipelines": PIPELINES, "expect": {"libm": "sse2"}, "isa": None}
    # The oldest x86-64 machine: both at once.
    configs["embree-sse2-libm-sse2"] = {
        "env": {"CROSSRAY_EMBREE_CONFIG": "isa=sse2", "GLIBC_TUNABLES": LIBM_SSE2_TUNABLES},
        "pipelines": ("trace",), "expect": {"embreeIsa": "sse2", "libm": "sse2"}, "isa": "sse2"}
    return configs


def supported_isas(crossray):
    """The Embree ISAs this CPU runs, as `crossray --version` reports them."""
    import subprocess
    out = subprocess.run([crossray, "--version"], capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("embree isa:") and "this CPU runs" in line:
            return line.split("this CPU runs", 1)[1].split()
    return []


def render_metadata(path):
    """The crossray:* attributes of an EXR, as `iinfo -v` (OpenImageIO) prints them."""
    import subprocess
    out = subprocess.run(["iinfo", "-v", path], capture_output=True, text=True).stdout
    found = {}
    for line in out.splitlines():
        line = line.strip()
        if line.startswith("crossray:") and ":" in line[9:]:
            key, value = line[9:].split(":", 1)
            found[key.strip()] = value.strip().strip('"')
    return found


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


def render_args(root, scene, pipeline, scene_file=None):
    """The crossray arguments (after the executable) of the reference render, minus -o.
    SCENE_FILE renders another file (a negative control) at SCENE's settings."""
    scene_rel = os.path.join("scenes", scene + ".yaml")
    film = _film(os.path.join(root, scene_rel))
    if scene_file:
        scene_rel = scene_file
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
