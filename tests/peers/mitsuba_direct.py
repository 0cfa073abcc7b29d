#!/usr/bin/env python3
"""Direct lighting against Mitsuba 3 on tests/peers/mitsuba_direct.yaml: crossray's
`lambert: normalized` (D/pi (N.L) C0 / d^2 from a point light, D/pi (N.L) C0 from a directional
one) against Mitsuba's diffuse BSDF under the exported point and directional emitters (path
tracer, max_depth 2: direct illumination only).

1. At the pixel centres (one sample, Mitsuba's stratified sampler without jitter): both evaluate
   the same formula at the same point, so they agree to float precision (Mitsuba's scalar_rgb is
   float32): within 1e-4 of the value plus 1e-6 on the pixels away from silhouettes (all but
   0.1% of them, for shadow edges through a pixel centre). Mitsuba picks one emitter at random
   per sample, so each emitter is rendered alone there and the images summed.
2. Over the pixel areas: crossray at 64 samples per pixel (an 8 x 8 grid) against Mitsuba at
   SPP random samples with two seeds. The two Mitsuba images give the noise: per object region R
   (its pixels away from silhouettes), the mean of Mitsuba's average over R has the standard
   error sigma_R = std(a - b) / (2 sqrt(n_R)) (a - b has variance 2 s^2 per pixel, the average
   (a + b)/2 has s^2/2), as Mitsuba's own regression tests derive their bounds from its
   variance; |mean_R(crossray) - mean_R((a + b)/2)| must stay within 5 sigma_R plus 1e-5 of the
   region's mean (crossray's own grid error and float rounding).

Run by any python3: it runs itself again with the Python of PEERS_DIR/mitsuba-venv
($CROSSRAY_PEERS_DIR, default build/peers; made by tools/install-peers), or exits 77 (1 when
CI=true) when that is missing.
  mitsuba_direct.py [--crossray CROSSRAY]
"""
import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools"))
from peers import common, mitsuba  # noqa: E402

SCENE = os.path.join(HERE, "mitsuba_direct.yaml")
# Mitsuba's scalar_rgb computes in float32: a relative 1e-4 of the value (some 800 ulps, for
# the dozens of float operations from the ray to the BSDF) plus 1e-6 absolute near the
# terminator, where N.L is a difference of nearly equal floats (its absolute error, a few ulps
# of 1, times radiances below 1).
CENTRE_TOLERANCE = 1e-4
CENTRE_FLOOR = 1e-6
SPP = 64
K_SIGMA = 5.0
FLOOR = 1e-5


def interior(ids):
    """common.interior of an H x W id image, as an H x W bool array."""
    import numpy as np
    height, width = ids.shape
    return np.array(common.interior(ids.ravel().tolist(), width, height)).reshape(height, width)


def rgb(channels):
    import numpy as np
    return np.stack([channels["R"], channels["G"], channels["B"]], axis=-1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--crossray", default=common.DEFAULT_CROSSRAY)
    args = parser.parse_args()
    why = mitsuba.run_in_venv()
    if why:
        return common.unavailable(why)
    import tempfile
    import numpy as np
    from peers import mitsuba_render

    ok = True
    with tempfile.TemporaryDirectory(prefix="crossray-mitsuba-") as folder:
        xml = os.path.join(folder, "direct.xml")
        warnings = mitsuba.export(args.crossray, SCENE, xml)
        if warnings:
            print("the exporter approximated the direct-lighting scene:\n  "
                  + "\n  ".join(warnings))
            return 1
        exr = os.path.join(folder, "crossray.exr")
        centre = mitsuba_render.render_crossray(args.crossray, SCENE, exr, 96, "id", spp=1)
        ids = np.rint(centre["id"]).astype(np.int64)
        height, width = ids.shape
        ours = rgb(centre)

        # 1. Pixel centres.
        peer_ids, _ = mitsuba_render.render_ids_depth(xml, width, height)
        theirs = mitsuba_render.render_centres(xml, width, height)
        # Away from silhouettes, and from shadow edges (where a pixel centre may lie within
        # rounding of the boundary): pixels whose 3 x 3 neighbours are all lit or all shadowed
        # alike in both images.
        stable = interior(ids) & interior(peer_ids) & (ids > 0)
        excess = (np.abs(theirs - ours) / (CENTRE_TOLERANCE * ours + CENTRE_FLOOR)).max(axis=-1)
        outliers = stable & (excess > 1)
        print(f"pixel centres: {stable.sum()} pixels, largest |difference| "
              f"{np.abs(theirs - ours)[stable].max():.2e}, largest relative to the bound "
              f"{excess[stable].max():.3f} (bound {CENTRE_TOLERANCE:.0e} x value + "
              f"{CENTRE_FLOOR:.0e}), {outliers.sum()} pixels above it")
        # A shadow edge passing within rounding of a pixel centre flips that pixel: allow 0.1%.
        if outliers.sum() > 0.001 * ids.size:
            ok = False

        # 2. Pixel areas, against Mitsuba's measured noise.
        area = rgb(mitsuba_render.render_crossray(args.crossray, SCENE, exr, 96, "id", spp=64))
        a = mitsuba_render.render_colour(xml, width, height, spp=SPP, seed=1)
        b = mitsuba_render.render_colour(xml, width, height, spp=SPP, seed=2)
        mean = (a + b) / 2
        print(f"pixel areas: crossray 64 spp, Mitsuba 2 x {SPP} spp")
        print(f"  {'object':>6} {'pixels':>6} {'channel':>7} {'crossray':>10} {'mitsuba':>10} "
              f"{'sigma':>9} {'|diff|/sigma':>12}")
        for object_id in sorted(int(i) for i in np.unique(ids[stable])):
            region = stable & (ids == object_id)
            n = int(region.sum())
            for c, name in enumerate("RGB"):
                ours_mean = float(area[..., c][region].mean())
                peer_mean = float(mean[..., c][region].mean())
                sigma = float((a[..., c][region] - b[..., c][region]).std()) / (2 * np.sqrt(n))
                diff = abs(ours_mean - peer_mean)
                bound = K_SIGMA * sigma + FLOOR * abs(peer_mean)
                ratio = diff / sigma if sigma > 0 else 0.0
                print(f"  {object_id:>6} {n:>6} {name:>7} {ours_mean:>10.6f} {peer_mean:>10.6f} "
                      f"{sigma:>9.2e} {ratio:>12.2f}" + ("  FAIL" if diff > bound else ""))
                if diff > bound:
                    ok = False
    print("mitsuba direct lighting: " + ("agrees" if ok else "DISAGREES"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
