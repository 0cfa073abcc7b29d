# alphaMode blend, closed form: an orthographic camera looks down at an emissive blended quad
# (E_f, alpha 0.25) at z = 1 over an emissive opaque plane (E_b) at z = 0, with no lights and no
# ambient light, so every pixel is exactly 0.25 E_f + 0.75 E_b (over-compositing).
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

ambient: 0

materials:
  behind: {diffuse: 0, specular: 0, emission: [0.2, 0.4, 0.8]}
  front: {diffuse: 0, specular: 0, emission: [1.0, 0.5, 0.25], alpha_mode: blend, alpha: 0.25}

objects:
  - {name: plane, shape: rectangle, width: 3, height: 3, material: behind}
  - name: veil
    shape: mesh
    positions: [-1.5, -1.5, 1,  1.5, -1.5, 1,  1.5, 1.5, 1,  -1.5, 1.5, 1]
    indices: [0, 1, 2,  0, 2, 3]
    material: front
