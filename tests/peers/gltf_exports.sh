#!/usr/bin/env bash
# Every shipped scene exports to .gltf (+ .bin and images) and to .glb, and the Khronos glTF
# validator finds no errors in either (docs/export.md, "Checking against the peers").
#   tests/peers/gltf_exports.sh CROSSRAY PEERS_DIR SCENES_DIR OUT_DIR
# Exit 77 (skipped) without the validator, except under CI=true.
set -uo pipefail

crossray=$1 peers_dir=$2 scenes_dir=$3 out=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
validator="node $here/gltf_validate.js $peers_dir/gltf-validator"
if ! command -v node >/dev/null ||
   [ ! -d "$peers_dir/gltf-validator/node_modules/gltf-validator" ]; then
  echo "the Khronos glTF validator not installed (tools/install-peers installs it)"
  [ "${CI:-}" = true ] && exit 1
  exit 77
fi
# No warning is accepted. The report's infos are listed; the exports give two kinds, both
# about data kept on purpose: UNUSED_OBJECT (a mesh's TEXCOORD_0 when its material has no map:
# the uvs are the scene's, and crossray's importer reads them) and UNUSED_MESH_TANGENT (the
# tangents of a mesh whose material has no normal map).

rm -rf "$out" && mkdir -p "$out"
status=0
for scene in "$scenes_dir"/*.yaml; do
  name=$(basename "$scene" .yaml)
  for ext in gltf glb; do
    mkdir -p "$out/$name-$ext"
    if ! "$crossray" export "$scene" -o "$out/$name-$ext/$name.$ext" 2>"$out/$name-$ext/notes.txt"; then
      echo "FAIL: crossray export $scene to .$ext"
      cat "$out/$name-$ext/notes.txt"
      status=1
      continue
    fi
    echo "$name.$ext: $(grep -c 'approximated:' "$out/$name-$ext/notes.txt") approximations"
    $validator "$out/$name-$ext/$name.$ext" || status=1
  done
done
[ $status -eq 0 ] && echo "gltf_exports: every scene's export is valid glTF 2.0"
exit $status
