#!/usr/bin/env python3
"""Geometry against Mitsuba 3 (label peers): every scene of scenes/ exported (crossray export
--to mitsuba at tools/peers/mitsuba.py's TESSELLATION), rendered by Mitsuba's aov integrator
(shape index, hit position) and by crossray (its id and depth AOVs) with one sample at each
pixel centre at 160 pixels wide; the object-id images must agree on all but 0.1% of the pixels,
and depth (the distance from the eye along the primary ray, in both) within a relative 5e-4
(tools/peers/mitsuba.py, DEPTH_TOLERANCE) on every pixel away from silhouettes. Prints each
scene's per-object coverage table.

Mitsuba runs in PEERS_DIR/mitsuba-venv ($CROSSRAY_PEERS_DIR, default build/peers; made by
tools/install-peers): exit 77 (1 when CI=true) when that is missing.
  mitsuba_geometry.py [--crossray CROSSRAY] [SCENE...]
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from peers import common, mitsuba  # noqa: E402

# Every scene Mitsuba can express: all of them (what the exporter approximates there, lights and
# materials, does not change the geometry; tessellated shapes are compared at a level fine enough
# for their chords to stay inside the tolerances).
SCENES = [
    "bump_shapes", "checker_plane", "cook_torrance", "environment_mirror", "gltf_normal_tiles",
    "instanced_gems", "mirror_corridor", "ortho_ellipsoids", "shapes_gallery", "showcase",
    "spot_lights", "three_spheres", "underwater",
]
WIDTH = 160  # and the height of the scene's aspect
# Silhouette pixels: a pixel centre that lies within float rounding of an edge may see either
# object. 0.1% of 160 x 90 .. 160 x 160 is 14 to 25 pixels, far above what a shared edge flips.
MAX_ID_MISMATCH = 0.001


def compare(crossray, name):
    scene = name if name.endswith(".yaml") else os.path.join(common.REPO, "scenes",
                                                             name + ".yaml")
    with tempfile.TemporaryDirectory(prefix="crossray-mitsuba-") as work:
        ours = common.crossray_ids(crossray, scene, WIDTH, None, work)
        peer, names = mitsuba.render_ids(crossray, scene, ours.width, ours.height, work)
    # Depth away from silhouettes: pixels whose 3 x 3 neighbourhood shows one object in both.
    away = [a and b for a, b in zip(common.interior(ours.ids, ours.width, ours.height),
                                    common.interior(peer.ids, peer.width, peer.height))]
    result = common.compare_ids(names, ours, peer, mitsuba.TITLE, depth_mask=away)
    differing = len(result["differing"])
    ok = differing <= MAX_ID_MISMATCH * result["total"] and result["depth_outside"] == 0
    text = result["text"]
    if not ok:
        text += (f"\nFAIL {name}: {differing} ids differ ({MAX_ID_MISMATCH:.1%} of the pixels "
                 f"allowed), {result['depth_outside']} depths beyond "
                 f"{mitsuba.DEPTH_TOLERANCE:.0e} relative (none allowed)")
    return text, ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--crossray", default=common.DEFAULT_CROSSRAY)
    parser.add_argument("scenes", nargs="*", default=SCENES,
                        help="names in scenes/ or paths of .yaml files (default: all)")
    args = parser.parse_args()
    if mitsuba.missing():
        return common.unavailable(mitsuba.missing())
    # Each scene starts Mitsuba's Python once: two scenes at a time on the two cores.
    return common.check_scenes(lambda name: compare(args.crossray, name), args.scenes, 2,
                               "Mitsuba 3 geometry")


if __name__ == "__main__":
    sys.exit(main())
