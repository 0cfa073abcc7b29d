"""Mitsuba 3's side of the Mitsuba peer (tools/peers/mitsuba.py): what runs inside the virtual
environment tools/install-peers makes (PEERS_DIR/mitsuba-venv), which has mitsuba (scalar_rgb
variant) and numpy. Import it as `peers.mitsuba_render` with tools/ on sys.path (tools/peers/
itself must not be on sys.path, or its mitsuba.py would hide the mitsuba package), or run it as

    python -m peers.mitsuba_render ids XML WIDTH HEIGHT EXR     (from tools/)
        render_ids_depth into an EXR with crossray's AOV channels: "id" and "Z" (0 on a miss).
    python -m peers.mitsuba_render beauty XML WIDTH HEIGHT EXR
        render_colour with the file's own sampler and integrator, as an RGB EXR.

    read_exr(path) -> {channel: H x W array}
    render_crossray(crossray, scene, exr, width, aovs, spp=None, height=None) -> {channel: array}
        `crossray trace` to an EXR, read back: "id" and "Z" (distance along the primary ray).
    render_ids_depth(xml, width, height) -> (ids, depth)
        Mitsuba's aov integrator (shape_index, position) with one sample at each pixel centre
        (the stratified sampler without jitter, a box filter): ids are crossray object ids (the
        exporter names each shape "object_<id>"; 0 where nothing is hit) and depth is the
        distance from the eye to the hit along the primary ray, crossray's Z (Mitsuba's own
        depth AOV starts at the near-clip plane); infinite on a miss.
    render_colour(xml, width, height, spp=None, seed=0, pixel_centres=False) -> H x W x 3 array
        The exported integrator (path, max_depth from the scene) and sampler at spp samples
        (None: the file's), or one sample at each pixel centre.
    render_centres(xml, width, height) -> H x W x 3 array
        The exported scene at the pixel centres, deterministic: Mitsuba's path tracer picks one
        emitter at random per sample, so each top-level emitter is rendered alone (one sample at
        each pixel centre) and the images are summed (lighting adds, 7.2).
"""
import os
import re
import sys

import numpy as np
import mitsuba as mi

from . import common

mi.set_variant("scalar_rgb")

# What a Mitsuba render reads of an exported file that a comparison changes: its sampler
# (pixel centres) and its integrator (AOVs). Written by src/export/mitsuba_export.cpp.
_SAMPLER = re.compile(r'<sampler type="[a-z]+">')
_INTEGRATOR = re.compile(r"<integrator .*?</integrator>", re.S)
_EMITTER = re.compile(r"^  <emitter .*?^  </emitter>\n", re.S | re.M)


def read_exr(path):
    """Every channel of an EXR file as float arrays, by name."""
    bitmap = mi.Bitmap(path)
    data = np.array(bitmap, dtype=np.float64).reshape(bitmap.height(), bitmap.width(), -1)
    return {field.name: data[..., i] for i, field in enumerate(bitmap.struct_())}


def render_crossray(crossray, scene, exr, width, aovs, spp=None, height=None, extra=()):
    """`crossray trace` at `width` (height from the scene's aspect unless given)."""
    command = [crossray, "trace", scene, "-o", exr, "--width", str(width), "--aov", aovs]
    if height is not None:
        command += ["--height", str(height)]
    if spp is not None:
        command += ["--spp", str(spp)]
    common.run(command + list(extra))
    return read_exr(exr)


def _load(xml, text, **params):
    """The scene of `text`, written beside `xml` so its relative PLY names resolve."""
    variant = os.path.splitext(xml)[0] + ".peer.xml"
    with open(variant, "w", encoding="utf-8") as f:
        f.write(text)
    try:
        # Unoptimized: Mitsuba would merge meshes of equal BSDFs into one shape.
        return mi.load_file(variant, optimize=False, **{k: str(v) for k, v in params.items()})
    finally:
        os.remove(variant)


def _pixel_centres(text):
    """One sample at each pixel centre: the stratified sampler's one stratum, unjittered."""
    return _SAMPLER.sub('<sampler type="stratified"><boolean name="jitter" value="false"/>',
                        text, count=1)


def render_ids_depth(xml, width, height):
    """(ids, depth) at the pixel centres; see the module's documentation."""
    with open(xml, encoding="utf-8") as f:
        text = _pixel_centres(f.read())
    text = _INTEGRATOR.sub('<integrator type="aov">'
                           '<string name="aovs" value="id:shape_index,p:position"/>'
                           '</integrator>', text, count=1)
    scene = _load(xml, text, spp=1, width=width, height=height)
    # shape_index k is scene.shapes()[k - 1]; 0 is a miss.
    ids = [0]
    for shape in scene.shapes():
        match = re.fullmatch(r"object_(\d+)", shape.id())
        if not match:
            raise RuntimeError(f"{xml}: shape '{shape.id()}' is not named object_<id>")
        ids.append(int(match.group(1)))
    image = np.array(mi.render(scene, spp=1), dtype=np.float64)
    index = np.rint(image[..., 0]).astype(np.int64)
    object_ids = np.array(ids)[index]
    sensor = scene.sensors()[0]
    to_world = np.array(sensor.world_transform().matrix, dtype=np.float64)
    eye = to_world[:3, 3]
    offset = image[..., 1:4] - eye
    if '<sensor type="orthographic">' in text:
        # crossray's orthographic rays start on the eye's plane: Z is along the view axis.
        forward = to_world[:3, 2] / np.linalg.norm(to_world[:3, 2])
        depth = offset @ forward
    else:
        depth = np.linalg.norm(offset, axis=-1)
    depth[object_ids == 0] = np.inf
    return object_ids, depth


def render_colour(xml, width, height, spp=None, seed=0, pixel_centres=False):
    """The exported scene as Mitsuba renders it, H x W x 3 linear RGB; with pixel_centres (and
    spp 1), its one sample at each pixel centre."""
    with open(xml, encoding="utf-8") as f:
        text = f.read()
    if pixel_centres:
        text = _pixel_centres(text)
    params = {"width": width, "height": height}
    if spp is not None:
        params["spp"] = spp
    scene = _load(xml, text, **params)
    return np.array(mi.render(scene, spp=spp or 0, seed=seed), dtype=np.float64)[..., :3]


def render_centres(xml, width, height):
    """Each emitter alone at the pixel centres, summed; see the module's documentation."""
    with open(xml, encoding="utf-8") as f:
        text = _pixel_centres(f.read())
    emitters = list(_EMITTER.finditer(text))
    total = np.zeros((height, width, 3))
    for keep in emitters:
        alone = text
        for other in reversed(emitters):
            if other is not keep:
                alone = alone[:other.start()] + alone[other.end():]
        scene = _load(xml, alone, spp=1, width=width, height=height)
        total += np.array(mi.render(scene, spp=1), dtype=np.float64)[..., :3]
    return total


def main(argv):
    """The command line of the module's documentation."""
    if len(argv) != 5 or argv[0] not in ("ids", "beauty"):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    what, xml, width, height, exr = argv[0], argv[1], int(argv[2]), int(argv[3]), argv[4]
    if what == "ids":
        ids, depth = render_ids_depth(xml, width, height)
        channels = np.stack([ids, np.where(ids > 0, depth, 0.0)], axis=-1)
        bitmap = mi.Bitmap(channels.astype(np.float32), mi.Bitmap.PixelFormat.MultiChannel,
                           ["id", "Z"])
    else:
        bitmap = mi.Bitmap(render_colour(xml, width, height).astype(np.float32),
                           mi.Bitmap.PixelFormat.RGB)
    bitmap.write(exr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
