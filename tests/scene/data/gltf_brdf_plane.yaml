# A plane under one point light with the inverse-square law, seen by an orthographic camera
# from +z: pixel (i, j)'s centre is the plane point (0.02 (i - 50), 0.02 (50 - j), 0), with
# N = V = +z. The tests give the plane a glTF metallic-roughness material shaded by the glTF
# BRDF (the YAML format has no metallic-roughness model of its own) and compare every pixel
# with the Sample Viewer's formula, f (N.L) C / d^2.
camera:
  projection: orthographic
  eye: [0, 0, 5]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  ortho_width: 2.02

film:
  width: 101
  height: 101
  spp: 1

render:
  max_depth: 0

ambient: 0

lights:
  - {type: point, position: [0.3, 0.2, 1], color: [1, 0.9, 0.7], attenuation: [0, 0, 1]}

materials:
  plane: {diffuse: [0.8, 0.5, 0.2], specular: 0}

objects:
  - {name: plane, shape: rectangle, width: 3, height: 3, material: plane}
