#!/usr/bin/env python3
"""Geometry against POV-Ray 3.7 (label peers): every scene of scenes/ exported with
`crossray export --variant ids` and rendered by POV-Ray at one sample per pixel centre, against
crossray's id and depth AOVs at the same size (--spp 1: the pixel centre too).

Passes when, per scene, at most 0.1 % of the pixels have different ids (a pixel centre within
rounding of a silhouette can fall on either side: the two renderers intersect in different
arithmetic) and where the ids agree the depths are within the tolerance of POV-Ray's 16-bit
encoding (tools/peers/povray.py, render_ids) on all but 0.1 % of them (the same silhouettes,
seen inside one object: a torus's inner rim). Prints the per-object coverage table.

Every scene is expressible: the id variant draws each object's geometry in a flat colour, so
texture maps, environments and materials, which POV-Ray's export approximates, play no part.
"""
import argparse
import glob
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from peers import common, povray  # noqa: E402

SCENES = sorted(glob.glob(os.path.join(common.REPO, "scenes", "*.yaml")))
# And one with an infinite plane, which no scene of scenes/ has.
EXTRA = [os.path.join(os.path.dirname(os.path.abspath(__file__)), "povray_far_plane.yaml")]
ALLOWED_FRACTION = 0.001  # silhouette pixels (the 0.1 %)


def check(args, name):
    scene = name if name.endswith(".yaml") else os.path.join(common.REPO, "scenes",
                                                             name + ".yaml")
    with tempfile.TemporaryDirectory(prefix="crossray-pov-") as work:
        ours = common.crossray_ids(args.crossray, scene, args.width, args.height, work)
        peer, names = povray.render_ids(args.crossray, scene, args.width, args.height, work)
        result = common.compare_ids(names, ours, peer, povray.TITLE)
    allowed = int(ALLOWED_FRACTION * result["total"])
    text = result["text"]
    ok = len(result["differing"]) <= allowed and result["depth_outside"] <= allowed
    if not ok:
        text += (f"\nFAIL {name}: {len(result['differing'])} ids and {result['depth_outside']} "
                 f"depths differ, {allowed} allowed")
    return text, ok


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--crossray", default=common.DEFAULT_CROSSRAY)
    parser.add_argument("--width", type=int, default=160)
    parser.add_argument("--height", type=int, default=120)
    parser.add_argument("scenes", nargs="*", default=SCENES + EXTRA,
                        help="names in scenes/ or paths of .yaml files (default: all)")
    args = parser.parse_args()
    if povray.missing():
        return common.unavailable(povray.missing())
    # The renders wait on process start-up far more than they compute: three scenes at a time.
    return common.check_scenes(lambda name: check(args, name), args.scenes, 3, "POV-Ray geometry")


if __name__ == "__main__":
    sys.exit(main())
