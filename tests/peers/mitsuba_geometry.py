#!/usr/bin/env python3
"""Geometry against Mitsuba 3: every scene of scenes/ exported (crossray export --to mitsuba),
rendered by Mitsuba's aov integrator (shape index, hit position) and by crossray (--aov id,depth)
with one sample at each pixel centre at 160 pixels wide; the object-id images must agree on all
but 0.1% of the pixels, and depth (the distance from the eye along the primary ray, in both)
within a relative 5e-4 on the pixels away from silhouettes. Prints each scene's per-object
coverage table.

Run by any python3: it runs itself again with the Python of PEERS_DIR/mitsuba-venv
(tools/install-peers), or exits 77 (1 when CI=true) when that is missing.
  mitsuba_geometry.py --crossray CROSSRAY --peers-dir PEERS_DIR
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools"))
import peers_launch  # noqa: E402  (tests/peers/peers_launch.py)

# Every scene Mitsuba can express: all of them (what the exporter approximates there, lights and
# materials, does not change the geometry; tessellated shapes are compared at a level fine enough
# for their chords to stay inside the tolerances below).
SCENES = [
    "bump_shapes", "checker_plane", "cook_torrance", "environment_mirror", "gltf_normal_tiles",
    "instanced_gems", "mirror_corridor", "ortho_ellipsoids", "shapes_gallery", "showcase",
    "spot_lights", "three_spheres", "underwater",
]
WIDTH = 160
# Level 64 cuts a circle into 256 chords: the largest gap between a chord and its arc is
# r (1 - cos(pi/256)) = 7.5e-5 r. For the scenes' largest tessellated radius in view (some 60
# pixels) that moves a silhouette by under 0.005 pixel, so tessellated silhouettes flip only
# the rare pixel centre within that distance of the edge.
TESSELLATION = 64
# Silhouette pixels: a pixel centre that lies within float rounding of an edge may see either
# object. 0.1% of 160 x 90 .. 160 x 160 is 14 to 25 pixels, far above what a shared edge flips.
MAX_ID_MISMATCH = 0.001
# Relative depth: Mitsuba intersects in float (some 1e-6 of the distance); the chord gap of
# the tessellated shapes, 7.5e-5 r, seen at a glancing angle down to cos = 0.15 away from the
# silhouettes (pixels whose 3 x 3 neighbourhood shows one object in both images) is 5e-4 r, and
# every object is farther than its radius from the eye. Measured: 6e-5 at most (ortho_ellipsoids).
DEPTH_TOLERANCE = 5e-4


def interior(ids):
    """Pixels whose 3 x 3 neighbourhood (clamped at the image border) has one id."""
    import numpy as np
    padded = np.pad(ids, 1, mode="edge")
    same = np.ones(ids.shape, dtype=bool)
    height, width = ids.shape
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            same &= padded[dy:dy + height, dx:dx + width] == ids
    return same


def compare(crossray, scene_name, folder):
    import numpy as np
    from peers import mitsuba
    scene = os.path.join(REPO, "scenes", scene_name + ".yaml")
    xml = os.path.join(folder, scene_name + ".xml")
    mitsuba.export(crossray, scene, xml, tessellation=TESSELLATION)
    ours = mitsuba.render_crossray(crossray, scene, os.path.join(folder, scene_name + ".exr"),
                                   WIDTH, "id,depth", spp=1)
    ids = np.rint(ours["id"]).astype(np.int64)
    depth = ours["Z"]
    height, width = ids.shape
    peer_ids, peer_depth = mitsuba.render_ids_depth(xml, width, height)

    mismatch = ids != peer_ids
    fraction = mismatch.mean()
    print(f"{scene_name}: {width} x {height}, id mismatch {mismatch.sum()} pixels "
          f"({100 * fraction:.3f}%, limit {100 * MAX_ID_MISMATCH:.1f}%)")
    print(f"  {'object':>6} {'crossray':>9} {'mitsuba':>9} {'coverage':>9}")
    total = ids.size
    for object_id in sorted(set(np.unique(ids)) | set(np.unique(peer_ids))):
        ours_count = int((ids == object_id).sum())
        theirs = int((peer_ids == object_id).sum())
        label = "miss" if object_id == 0 else str(object_id)
        print(f"  {label:>6} {ours_count:>9} {theirs:>9} {100 * ours_count / total:>8.2f}%")
    ok = fraction <= MAX_ID_MISMATCH

    hit = (ids > 0) & ~mismatch & interior(ids) & interior(peer_ids)
    relative = np.abs(peer_depth[hit] - depth[hit]) / depth[hit]
    worst = float(relative.max()) if relative.size else 0.0
    print(f"  depth: {hit.sum()} interior pixels, largest relative difference {worst:.2e} "
          f"(limit {DEPTH_TOLERANCE:.0e})")
    if worst > DEPTH_TOLERANCE:
        ok = False
    if not ok:
        print(f"FAIL {scene_name}")
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--crossray", required=True)
    parser.add_argument("--peers-dir", required=True)
    parser.add_argument("--scene", action="append", help="only these scenes (names)")
    args = parser.parse_args()
    peers_launch.run_in_mitsuba_venv(args.peers_dir)
    import tempfile
    failed = []
    with tempfile.TemporaryDirectory(prefix="crossray-mitsuba-") as folder:
        for name in args.scene or SCENES:
            if not compare(args.crossray, name, folder):
                failed.append(name)
    if failed:
        print(f"mitsuba geometry: {len(failed)} scenes disagree: {', '.join(failed)}")
        return 1
    print(f"mitsuba geometry: {len(args.scene or SCENES)} scenes agree")
    return 0


if __name__ == "__main__":
    sys.exit(main())
