#!/usr/bin/env python3
"""Direct lighting against POV-Ray 3.7 (label peers), to the last digit POV-Ray's output holds.

tests/peers/povray_direct.yaml uses only what the two renderers compute alike (docs/export.md,
"POV-Ray 3.7"): pigment x ambient x ambient_light = D A, diffuse 1 with brilliance 1 = D (N.L),
specular S roughness 1/m = S (N.H)^m with S grey, a parallel light, a point light and spots
whose attenuation and exponent POV-Ray's fade and tightness give exactly, shadow rays, no
recursion. Its export must need no approximation (--strict).
Both render one sample at each pixel centre; POV-Ray writes a 16-bit PNG with File_Gamma 1.0,
i.e. round(65535 v) of its linear value v.

Tolerance: half a 16-bit step (POV-Ray rounds to nearest) plus 0.01 of a step (1.5e-7) for
POV-Ray's single-precision colours and the 9 digits oiiotool prints crossray's floats with;
measured: 0.503 of a step at worst. Every pixel of every channel must be inside it.

Also: `crossray export --strict` refuses a scene POV-Ray can only approximate (scenes/
cook_torrance.yaml: Cook-Torrance) with exit code 2 and writes nothing.
"""
import argparse
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from peers import common, povray  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "povray_direct.yaml")
TOLERANCE = 0.51 / 65535.0


def strict_refuses(crossray, work):
    out = os.path.join(work, "refused.pov")
    done = subprocess.run([crossray, "export", os.path.join(common.REPO, "scenes",
                                                            "cook_torrance.yaml"),
                           "--strict", "-o", out], capture_output=True, text=True)
    print(f"export --strict of cook_torrance.yaml: exit {done.returncode}: {done.stderr.strip()}")
    return done.returncode == 2 and "approximated" in done.stderr and not os.path.exists(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--crossray", default=common.DEFAULT_CROSSRAY)
    args = parser.parse_args()
    if povray.missing():
        return common.unavailable(povray.missing())
    width, height = 160, 120
    with tempfile.TemporaryDirectory(prefix="crossray-pov-") as work:
        if not strict_refuses(args.crossray, work):
            print("FAIL: --strict did not refuse the approximating scene with exit 2")
            return 1
        exr = os.path.join(work, "crossray.exr")
        common.run([args.crossray, "trace", SCENE, "-o", exr, "--spp", "1", "--aov", "none",
                    "--quiet"])
        pov = povray.export(args.crossray, SCENE, width, height, work, "beauty", strict=True)
        png = povray.render(pov, width, height, os.path.join(work, "povray.png"), ["-A"])
        _, _, names, ours = common.read_pixels(exr)
        _, _, _, peer = common.read_pixels(png)
    worst = 0.0
    outside = 0
    for p, q in zip(ours, peer):
        for c in range(3):
            error = abs(p[names.index("RGB"[c])] - q[c] / 65535.0)
            worst = max(worst, error)
            outside += error > TOLERANCE
    print(f"direct lighting ({width}x{height}, 3 channels): worst |crossray - POV-Ray| = "
          f"{worst * 65535:.4f} of a 16-bit step ({worst:.3g}); {outside} values beyond "
          f"{TOLERANCE * 65535:.2f} steps")
    return 0 if outside == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
