# A normal-mapped glTF model (scenes/models/normal_tiles.gltf, made by tools/make-assets): two
# tiles with glTF's metallic-roughness material, a base-colour map and a tangent-space normal
# map with the file's TANGENT, the right tile's uvs mirrored (its w = -1). Both tiles must show
# the same bumps lit from the same side: the handedness (7.40) carries the mirror.
camera:
  eye: [0, 3.2, 3.4]
  look_at: [0, 0, 0.1]
  up: [0, 1, 0]
  horizontal_fov: 55

film:
  width: 640
  height: 400
  spp: 4

render:
  max_depth: 1
  background: [0.1, 0.1, 0.12]

ambient: 0.1

lights:
  - type: point
    name: grazing key        # low, from -x: bumps cast clear highlights and shading
    position: [-3.5, 1.2, 0.5]
    color: [1.6, 1.5, 1.4]
    attenuation: [1, 0, 0.02]
  - type: directional
    name: fill
    direction: [0.3, -1, -0.4]
    color: 0.25

objects:
  - name: tiles
    gltf: models/normal_tiles.gltf
