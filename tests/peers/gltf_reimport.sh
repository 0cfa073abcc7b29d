#!/usr/bin/env bash
# Re-imports glTF exports into crossray (docs/export.md, "Checking against the peers"):
#   tests/peers/gltf_reimport.sh CROSSRAY SOURCE_DIR OUT_DIR
# - Geometry: scenes with analytic shapes, orthographic and perspective cameras, instances and
#   meshes, exported at tessellation level 64, render the same object ids and depth as the
#   scene itself.
# - Shading: a scene whose materials are glTF metallic-roughness already and whose lights glTF
#   expresses exactly (tests/peers/gltf_roundtrip.yaml) exports with --strict (no
#   approximation) and renders the same image.
set -uo pipefail

crossray=$1 source_dir=$2 out=$3
rm -rf "$out" && mkdir -p "$out"
status=0
trace() {  # SCENE OUT.exr WIDTH [options]: a small render, no progress
  local scene=$1 exr=$2 width=$3
  shift 3
  "$crossray" trace "$scene" -o "$exr" --width "$width" --spp 1 --quiet "$@"
}
same() {  # A.exr B.exr CHANNELS ABS REL: crossray diff, failing (and warning) only when more
  # than 0.1 % of the pixels differ by more than ABS and by more than REL times the value
  "$crossray" diff "$1" "$2" --channels "$3" --fail "$4" --failrelative "$5" --failpercent 0.1 \
    --warn "$4" --warnrelative "$5" --warnpercent 0.1
}

# Level 64 cuts a full turn into 256 chords, whose sagitta r (1 - cos(pi/256)) is 7.5e-5 r: in
# these scenes (curved objects of radius 0.8 or less, seen from 4 units or more, floors flat)
# at most 6e-5 along the normal, a relative depth error of at most 1.5e-5 / sin of the
# grazing angle: below 1e-3 but within a degree of a silhouette. Silhouettes move by at most
# 7.5e-5 r, a small fraction of a pixel at 160 pixels across: only pixels whose centre falls in
# that sliver change object, far fewer than the 0.1 % of the image allowed (the issue's
# allowance for silhouette pixels). instanced_gems is left out: its floor is the top of a
# sphere of radius 100 seen at grazing angles, where the chords' depth error over the sine of
# the angle exceeds 1e-3 on most of the floor (measured: 63 % of the pixels at level 64,
# 0.3 % at level 256, all near its horizon).
for name in three_spheres shapes_gallery ortho_ellipsoids checker_plane spot_lights \
  cook_torrance; do
  scene=$source_dir/scenes/$name.yaml
  "$crossray" export "$scene" -o "$out/$name.glb" --tessellation 64 2>/dev/null || {
    echo "FAIL: crossray export $scene"
    status=1
    continue
  }
  trace "$scene" "$out/$name.exr" 160 --aov id,depth --z-miss 0 --max-depth 0 &&
    trace "$out/$name.glb" "$out/$name-gltf.exr" 160 --aov id,depth --z-miss 0 --max-depth 0 || {
    echo "FAIL: rendering $name"
    status=1
    continue
  }
  echo "$name: object ids"
  same "$out/$name.exr" "$out/$name-gltf.exr" id 0.5 0 || status=1
  echo "$name: depth"
  same "$out/$name.exr" "$out/$name-gltf.exr" Z 0 1e-3 || status=1
done

# Shading. The tiles are glTF meshes, written back as the very floats they were read from, and
# the camera and lights come back to the last bit or two (tests/export: directions are
# normalized again), so at most rounding in the rays could separate the two images (measured:
# none, they are identical); 1e-5 leaves room for a last-bit change of the camera's basis,
# and 0.1 % of the pixels may differ more (a silhouette pixel whose centre lies on an edge).
roundtrip=$source_dir/tests/peers/gltf_roundtrip.yaml
if "$crossray" export "$roundtrip" -o "$out/roundtrip.gltf" --strict; then
  trace "$roundtrip" "$out/roundtrip.exr" 320 --aov none &&
    trace "$out/roundtrip.gltf" "$out/roundtrip-gltf.exr" 320 --aov none || status=1
  echo "roundtrip: beauty"
  same "$out/roundtrip.exr" "$out/roundtrip-gltf.exr" R,G,B 1e-5 0 || status=1
else
  echo "FAIL: $roundtrip does not export without approximations"
  status=1
fi
[ $status -eq 0 ] && echo "gltf_reimport: the exports render as their scenes"
exit $status
