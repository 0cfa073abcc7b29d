# A Lambert plane under an orthographic camera with a constant occlusion map (R = 32768 / 65535,
# scenes/textures/flat_height.png) at strength 0.5, lit straight down by a directional light:
# every pixel is D (A (1 + 0.5 (R - 1)) + C) (7.28 with glTF's occlusion on the ambient term).
camera:
  projection: orthographic
  eye: [0, 0, 5]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  ortho_width: 2

film:
  width: 16
  height: 16
  spp: 1

render:
  max_depth: 0

ambient: 0.4

lights:
  - {type: directional, direction: [0, 0, -1], color: [0.5, 0.25, 0.125]}

materials:
  occluded:
    diffuse: [0.8, 0.6, 0.4]
    specular: 0
    occlusion_map: {file: ../../../scenes/textures/flat_height.png}
    occlusion_strength: 0.5

objects:
  - {name: plane, shape: rectangle, width: 3, height: 3, material: occluded}
