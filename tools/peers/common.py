"""What every peer comparison shares: running commands, reading images through oiiotool,
crossray's own id and depth passes (and a peer's written alike), the pixels away from
silhouettes, the id comparison with its per-object coverage table, a check run over many scenes,
the heat map of differing pixels and the report page (crossray report, docs/references.md)."""
import concurrent.futures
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


def run(command, cwd=None):
    """Runs a command (in `cwd` if given); returns its output, stops with it on failure."""
    done = subprocess.run(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          cwd=cwd)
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
    """crossray's id and depth AOVs at one sample per pixel centre (--spp 1), height None for
    the scene's aspect; with `shown`, the id pass as an image for the report too."""
    exr = os.path.join(work, "crossray_ids.exr")
    size = ["--width", str(width)] + (["--height", str(height)] if height is not None else [])
    run([crossray, "trace", scene, "-o", exr, *size, "--spp", "1", "--max-depth", "0",
         "--shadows", "off", "--aov", "depth,id", "--quiet", "--z-miss", "0"])
    # The reference: no tolerance of its own.
    return read_ids(exr, "crossray ids", None, shown, oiiotool)


def read_ids(exr, label, depth_tolerance, shown=False, oiiotool="oiiotool"):
    """The Ids of an EXR with the channels "id" and "Z" (crossray's AOVs, or a peer's written
    alike); with `shown`, the ids / 255 in an 8-bit file beside it, labelled `label`."""
    w, h, names, pixels = read_pixels(exr, oiiotool)
    i_id, i_z = names.index("id"), names.index("Z")
    ids = [int(p[i_id]) for p in pixels]
    depth = [p[i_z] if p[i_id] else None for p in pixels]
    images = []
    if shown:
        png = os.path.splitext(exr)[0] + ".png"
        run([oiiotool, exr, "--ch", "id,id,id", "--mulc", repr(1.0 / 255.0), "-d", "uint8", "-o",
             png])
        images.append((label, png, "display"))
    return Ids(w, h, ids, depth, depth_tolerance, images)


def interior(ids, width, height):
    """Per pixel (row by row from the top), whether its 3 x 3 neighbourhood (clamped at the
    image border) holds one id: the pixels away from silhouettes."""
    out = []
    for y in range(height):
        rows = [ids[r * width:(r + 1) * width] for r in (max(y - 1, 0), y, min(y + 1, height - 1))]
        for x in range(width):
            left, right = max(x - 1, 0), min(x + 1, width - 1)
            centre = rows[1][x]
            out.append(all(row[left] == centre and row[x] == centre and row[right] == centre
                           for row in rows))
    return out


def compare_ids(names, ours, peer, peer_title, depth_mask=None):
    """Counts the pixels whose ids differ and the depth errors where they agree (and where
    depth_mask, one bool per pixel, is true, if given). Returns a dict: "text" (the summary and
    the per-object coverage table, to print), "total", "differing" (their pixel indices),
    "depth_compared", "depth_outside" (pixel counts), "worst_depth" (of the tolerance) and
    "rows"."""
    if (ours.width, ours.height) != (peer.width, peer.height):
        raise SystemExit(f"id passes differ in size: crossray {ours.width}x{ours.height}, "
                         f"{peer_title} {peer.width}x{peer.height}")
    count = len(names)
    ours_pixels = [0] * count
    peer_pixels = [0] * count
    wrong = [0] * count  # pixels crossray gives to this object and the peer does not
    differing = []
    depth_compared = depth_outside = 0
    worst_depth = 0.0  # the largest |error| / tolerance
    for i, (a, b) in enumerate(zip(ours.ids, peer.ids)):
        if a >= count or b >= count:
            raise SystemExit(f"id pass holds id {max(a, b)}: the scene has {count - 1} objects")
        ours_pixels[a] += 1
        peer_pixels[b] += 1
        if a != b:
            differing.append(i)
            wrong[a] += 1
        elif a and peer.depth is not None and (depth_mask is None or depth_mask[i]):
            depth_compared += 1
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
        line += (f"; depth outside its tolerance at {depth_outside} of {depth_compared} pixels "
                 f"(worst {worst_depth:.3f} of the tolerance)")
    out.append(line)
    out.append(f"  {'id':>3}  {'object':<24} {'crossray':>9} {peer_title:>9} {'differ':>7}")
    rows = []
    for i, name in enumerate(names):
        out.append(f"  {i:>3}  {name[:24]:<24} {ours_pixels[i]:>9} {peer_pixels[i]:>9} "
                   f"{wrong[i]:>7}")
        rows.append((i, name, ours_pixels[i], peer_pixels[i], wrong[i]))
    return {"text": "\n".join(out), "total": total, "differing": differing,
            "depth_compared": depth_compared, "depth_outside": depth_outside,
            "worst_depth": worst_depth, "rows": rows}


def check_scenes(check, scenes, workers, what):
    """Runs check(scene) -> (text, ok) for every scene, `workers` at a time, prints each
    scene's text in order and the verdict; returns the exit code, 0 when every scene is ok."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(check, scenes))
    failed = []
    for scene, (text, ok) in zip(scenes, results):
        print(f"== {os.path.basename(scene)}\n{text}")
        if not ok:
            failed.append(scene)
    if failed:
        print(f"{what}: {len(failed)} of {len(scenes)} scenes disagree: {', '.join(failed)}")
        return 1
    print(f"{what}: all {len(scenes)} scenes agree")
    return 0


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


POV_OBJECT_LINE = r"// object ([0-9]+)(?: '(.*)')?$"


def object_names(path, pattern=POV_OBJECT_LINE):
    """'background' and the object names (id = position) of an export's lines that match
    `pattern` (groups: the id, the name if any); by default the `// object N 'name'` lines
    every POV-Ray export writes."""
    names = ["background"]
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(pattern, line.rstrip("\n"))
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
