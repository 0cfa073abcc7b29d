#!/usr/bin/env python3
"""Negative controls of the regression comparison (docs/references.md, "Thresholds and why"):
each is a deliberate small change to a scene that the comparison with the unchanged scene's
reference must fail, in the layer named. Together they bound the thresholds from above, as the
portability label bounds them from below: a light 1 % brighter (colour), a normal map's sign
flipped (colour and normals), the camera moved by 1e-4 along its view (depth).

  test_negative_controls.py CROSSRAY SCRATCH_DIR
"""
import json
import os
import re
import shutil
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "tools"))
import refs_settings  # noqa: E402

crossray, scratch = sys.argv[1], os.path.abspath(sys.argv[2])
shutil.rmtree(scratch, ignore_errors=True)
os.makedirs(scratch)
failures = []


def scene_path(name):
    return os.path.join(root, "scenes", name + ".yaml")


def brighter_key_light():
    # Lights are appended after the included file's: a copy of three_spheres' key light at 1 %
    # of its colour makes that light exactly 1 % brighter (the shading is linear in it).
    return "three_spheres", f"""include: [{scene_path('three_spheres')}]
lights:
  - type: point
    position: [3, 5, 4]
    color: [0.01, 0.0095, 0.009]
    attenuation: [1, 0, 0.01]
""", ("colour, albedo, normals",)


def moved_camera():
    # three_spheres' eye is (0, 1.6, 6) looking at (0, 0.8, 0): 1e-4 further along z.
    return "three_spheres", f"""include: [{scene_path('three_spheres')}]
camera:
  eye: [0, 1.6, 6.0001]
""", ("depth",)


def flipped_normal_map():
    # The glTF model with its normal texture's scale -1 (x and y of every decoded normal
    # negated), in a copy of its folder; the scene file otherwise as committed.
    models = os.path.join(scratch, "models")
    shutil.copytree(os.path.join(root, "scenes", "models"), models)
    gltf = os.path.join(models, "normal_tiles.gltf")
    with open(gltf, encoding="utf-8") as f:
        model = json.load(f)
    for material in model["materials"]:
        if "normalTexture" in material:
            material["normalTexture"]["scale"] = -1.0 * material["normalTexture"].get("scale", 1.0)
    with open(gltf, "w", encoding="utf-8") as f:
        json.dump(model, f)
    with open(scene_path("gltf_normal_tiles"), encoding="utf-8") as f:
        text = f.read()
    text, n = re.subn(r"gltf: models/normal_tiles\.gltf", f"gltf: {gltf}", text)
    assert n == 1, "gltf_normal_tiles.yaml no longer names models/normal_tiles.gltf"
    return "gltf_normal_tiles", text, ("colour, albedo, normals",)


for control in (brighter_key_light, moved_camera, flipped_normal_map):
    scene, text, must_fail = control()
    changed = os.path.join(scratch, control.__name__ + ".yaml")
    with open(changed, "w", encoding="utf-8") as f:
        f.write(text)
    render = os.path.join(scratch, control.__name__ + ".exr")
    args = refs_settings.render_args(root, scene, "trace", scene_file=changed)
    r = subprocess.run([crossray, *args, "-o", render], cwd=root, capture_output=True, text=True)
    if r.returncode != 0:
        failures.append(f"{control.__name__}: crossray exited {r.returncode}: {r.stderr}")
        continue
    reference = os.path.join(root, "reference", f"{scene}-trace.exr")
    code, groups = refs_settings.compare(crossray, root, reference, render, "trace")
    failed = {label: (j or {}).get("failPixels") for label, c, j, _ in groups if c >= 2}
    print(f"{control.__name__} vs {os.path.basename(reference)}: exit {code}, failing layers "
          f"{failed or 'none'}")
    if code < 2:
        failures.append(f"{control.__name__}: the comparison passed (exit {code}); it must fail")
    for label in must_fail:
        if label not in failed:
            failures.append(f"{control.__name__}: layer '{label}' did not fail")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("PASS: every negative control fails the regression comparison")
