"""POV-Ray 3.7 as a peer: the scene through `crossray export --to pov` (docs/export.md,
"POV-Ray 3.7"), rendered by Debian's povray at one sample per pixel centre (-A: no
anti-aliasing) into 16-bit PNG files with File_Gamma 1.0, so the values come out linear."""
import os
import shutil

from . import common

NAME = "povray"
TITLE = "POV-Ray"
INSTALL_HINT = "POV-Ray 3.7 not installed (tools/install-peers installs Debian's povray as root)"


def executable():
    return shutil.which("povray")


def missing():
    return None if executable() else INSTALL_HINT


def export(crossray, scene, width, height, work, variant, strict=False):
    """The scene as POV-Ray SDL at width x height; returns the .pov path."""
    pov = os.path.join(work, f"povray_{variant}.pov")
    command = [crossray, "export", scene, "--to", "pov", "--variant", variant, "--width",
               str(width), "--height", str(height), "-o", pov]
    common.run(command + (["--strict"] if strict else []))
    return pov


def render(pov, width, height, output, extra=()):
    """POV-Ray's render of `pov` into a 16-bit linear PNG; -D no display, -V quiet, -GR no
    render-progress stream."""
    common.run([executable(), "+I" + pov, "+O" + output, f"+W{width}", f"+H{height}", "-D", "-V",
                "-GR", "+FN16", "File_Gamma=1.0", *extra])
    return output


def depth_range(pov):
    with open(pov, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#declare CrossrayDepthRange = "):
                return float(line.split("=", 1)[1].strip().rstrip(";"))
    raise SystemExit(f"{pov}: no CrossrayDepthRange")


def render_ids(crossray, scene, width, height, work, shown=False):
    """The id variant (red id / 255, green distance / CrossrayDepthRange) in 16 bits: an id
    comes out as id x 257 exactly; a distance d as G = d / range x 65535, which POV-Ray rounds
    down (measured), so d is within range / 65535 of G x range / 65535 (and 1e-6 d for the two
    renderers' intersection arithmetic). POV-Ray rounds to nearest in fact (the worst error
    measured is half a step): the tolerance of one step leaves the other half for the
    intersections. `shown`: images for the report too."""
    pov = export(crossray, scene, width, height, work, "ids")
    png = render(pov, width, height, os.path.join(work, "povray_ids.png"), ["-A"])
    w, h, _, pixels = common.read_pixels(png)
    scale = depth_range(pov) / 65535.0
    ids = []
    depth = []
    for p in pixels:
        if p[0] % 257:
            raise SystemExit(f"{png}: red {p[0]} is not an id x 257")
        ids.append(p[0] // 257)
        depth.append(p[1] * scale if p[0] else None)
    images = []
    if shown:
        shown_png = os.path.join(work, "povray_ids_shown.png")
        common.run(["oiiotool", png, "--ch", "R,R,R", "-d", "uint8", "-o", shown_png])
        images.append(("POV-Ray ids", shown_png, "display"))
    return (common.Ids(w, h, ids, depth, lambda d: scale + 1e-6 * d, images),
            common.object_names(pov))


def render_beauty(crossray, scene, width, height, work):
    """The scene as it looks in POV-Ray (anti-aliased as its film's samples say), as a linear
    EXR for the report."""
    pov = export(crossray, scene, width, height, work, "beauty")
    png = render(pov, width, height, os.path.join(work, "povray.png"), ["+A0.0", "+AM1", "+R3"])
    exr = os.path.join(work, "povray.exr")
    common.run(["oiiotool", png, "-d", "float", "-o", exr])
    return exr
