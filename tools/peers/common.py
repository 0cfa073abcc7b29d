"""What every peer comparison shares: running commands, reading images through oiiotool,
crossray's own id and depth passes, the id comparison with its per-object coverage table, the
heat map of differing pixels and the report page (crossray report, docs/references.md)."""
import json
import re
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_CROSSRAY = os.path.join(REPO, "build", "src", "crossray")


class Ids:
    """One renderer's id pass: ids[i] the object id of pixel i (0 background, row by row from
    the top), depth[i] the distance from the eye along the primary ray (None where nothing was
    hit), depth_tolerance(d) the largest error the output's encoding allows at distance d, and
    images: (label, path, kind) for the report."""

    def __init__(self, width, height, ids, depth, depth_tolerance, images):
        self.width, self.height = width, height
        self.ids, self.depth = ids, depth
        self.depth_tolerance = depth_tolerance
        self.images = images


def unavailable(message):
    """The exit code of a check that cannot run: 77 (skipped), or 1 where CI=true, which must
    have every peer."""
    print(message, file=sys.stderr)
    return 1 if os.environ.get("CI") == "true" else 77


def run(command):
    """Runs a command; its output on failure."""
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if done.returncode != 0:
        raise SystemExit(f"failed ({done.returncode}): {' '.join(command)}\n{done.stdout[-3000:]}")
    return done.stdout


def read_pixels(path, oiiotool="oiiotool"):
    """(width, height, channel names, pixels) of any image oiiotool reads, in one oiiotool run:
    pixels[i] a tuple of the channels, row by row from the top; integers for integer files
    (their stored values), floats else."""
    lines = run([oiiotool, "-v", "--info", "--dumpdata", path]).splitlines()
    width = height = None
    names = []
    pixels = []
    for line in lines:
        line = line.strip()
        if line.startswith("Pixel ("):
            values = line.split("):", 1)[1].split("(")[0].split()
            pixels.append(tuple(float(v) if "." in v or "e" in v or "n" in v else int(v)
                                for v in values))
        elif "channel list:" in line:
            names = [c.strip() for c in line.split(":", 1)[1].split(",")]
        elif width is None and " x " in line and "channel" in line:
            size = line.split(":", 1)[1].split(",")[0].split("x")
            width, height = int(size[0]), int(size[1])
    if width is None or len(pixels) != width * height or not names:
        raise SystemExit(f"{path}: oiiotool gave {len(pixels)} pixels, size {width}x{height}")
    return width, height, names, pixels


def crossray_ids(crossray, scene, width, height, work, shown=False, oiiotool="oiiotool"):
    """crossray's id and depth AOVs at one sample per pixel centre (--spp 1); with `shown`, the
    id pass as an image for the report too."""
    exr = os.path.join(work, "crossray_ids.exr")
    run([crossray, "trace", scene, "-o", exr, "--width", str(width), "--height", str(height),
         "--spp", "1", "--max-depth", "0", "--shadows", "off", "--aov", "depth,id", "--quiet",
         "--z-miss", "0"])
    w, h, names, pixels = read_pixels(exr, oiiotool)
    i_id, i_z = names.index("id"), names.index("Z")
    ids = [int(p[i_id]) for p in pixels]
    depth = [p[i_z] if p[i_id] else None for p in pixels]
    images = []
    if shown:
        # Ids / 255 in an 8-bit file, as the peers show theirs.
        png = os.path.join(work, "crossray_ids.png")
        run([oiiotool, exr, "--ch", "id,id,id", "--mulc", repr(1.0 / 255.0), "-d", "uint8", "-o",
             png])
        images.append(("crossray ids", png, "display"))
    return Ids(w, h, ids, depth, None, images)  # the reference: no tolerance of its own


def compare_ids(names, ours, peer, peer_title):
    """Counts the pixels whose ids differ and the depth errors where they agree. Returns a dict:
    "text" (the summary and the per-object coverage table, to print), "total", "differing"
    (their pixel indices), "depth_outside", "worst_depth" (of the tolerance) and "rows"."""
    if (ours.width, ours.height) != (peer.width, peer.height):
        raise SystemExit(f"id passes differ in size: crossray {ours.width}x{ours.height}, "
                         f"{peer_title} {peer.width}x{peer.height}")
    count = len(names)
    ours_pixels = [0] * count
    peer_pixels = [0] * count
    wrong = [0] * count  # pixels crossray gives to this object and the peer does not
    differing = []
    depth_outside = 0
    worst_depth = 0.0  # the largest |error| / tolerance
    for i, (a, b) in enumerate(zip(ours.ids, peer.ids)):
        if a >= count or b >= count:
            raise SystemExit(f"id pass holds id {max(a, b)}: the scene has {count - 1} objects")
        ours_pixels[a] += 1
        peer_pixels[b] += 1
        if a != b:
            differing.append(i)
            wrong[a] += 1
        elif a and peer.depth is not None:
            d0, d1 = ours.depth[i], peer.depth[i]
            tolerance = peer.depth_tolerance(d0)
            ratio = abs(d1 - d0) / tolerance
            worst_depth = max(worst_depth, ratio)
            if ratio > 1.0:
                depth_outside += 1
    total = ours.width * ours.height
    out = []
    line = (f"coverage ({ours.width}x{ours.height}, one ray per pixel centre): "
            f"{len(differing)} of {total} pixels differ")
    if peer.depth is not None:
        line += (f"; depth outside its tolerance at {depth_outside} pixels (worst "
                 f"{worst_depth:.3f} of the tolerance)")
    out.append(line)
    out.append(f"  {'id':>3}  {'object':<24} {'crossray':>9} {peer_title:>9} {'differ':>7}")
    rows = []
    for i, name in enumerate(names):
        out.append(f"  {i:>3}  {name[:24]:<24} {ours_pixels[i]:>9} {peer_pixels[i]:>9} "
                   f"{wrong[i]:>7}")
        rows.append((i, name, ours_pixels[i], peer_pixels[i], wrong[i]))
    return {"text": "\n".join(out), "total": total, "differing": differing,
            "depth_outside": depth_outside, "worst_depth": worst_depth, "rows": rows}


def write_heat_map(path, width, height, differing, oiiotool="oiiotool"):
    """White where the ids differ, black elsewhere, as an 8-bit RGB PNG."""
    marked = bytearray(3 * width * height)
    for i in differing:
        marked[3 * i:3 * i + 3] = b"\xff\xff\xff"
    ppm = path + ".ppm"
    with open(ppm, "wb") as f:
        f.write(f"P6\n{width} {height}\n255\n".encode() + bytes(marked))
    run([oiiotool, ppm, "-o", path])
    os.remove(ppm)


def object_names(pov_path):
    """'background' and the object names (id = position) of an export's
    `// object N 'name'` lines (every exporter's id variant writes them)."""
    names = ["background"]
    with open(pov_path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"// object ([0-9]+)(?: '(.*)')?$", line.rstrip("\n"))
            if m:
                names.append(m.group(2) or f"object {m.group(1)}")
    return names


def write_report(crossray, work, title, status, message, metrics, images, page):
    """One report entry (docs/references.md, "The report") and the page `crossray report`
    makes of it."""
    entry = {"title": title, "status": status, "severity": 0.0 if status == "pass" else 1.0,
             "message": message,
             "metrics": [{"name": n, "value": v, "bad": bad} for n, v, bad in metrics],
             "images": [{"label": label, "path": path, "kind": kind}
                        for label, path, kind in images]}
    entry_path = os.path.join(work, "report-entry.json")
    with open(entry_path, "w", encoding="utf-8") as f:
        json.dump(entry, f, indent=1)
    run([crossray, "report", entry_path, "-o", page, "--title", title])
