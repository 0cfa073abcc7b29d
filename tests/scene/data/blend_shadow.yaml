# alphaMode blend casting shadows: a Lambert floor (D = 0.8) at z = 0 lit by a directional light
# travelling along (1, 0, -1) / sqrt(2), under a blended quad at z = 1 over x in [-1.5, -0.5],
# whose shadow falls on x in [-0.5, 0.5]. The orthographic camera looks straight down, so the
# centre pixel sees the floor beside the quad: D C (N.L) = 0.8 / sqrt(2) when the quad's alpha
# is below 0.5 (it casts no shadow), 0 when it is 0.5 or more.
camera:
  projection: orthographic
  eye: [0, 0, 5]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  ortho_width: 4

film:
  width: 32
  height: 32
  spp: 1

render:
  max_depth: 0
  shadows: true

ambient: 0

lights:
  - {type: directional, direction: [1, 0, -1], color: 1}

materials:
  floor: {diffuse: 0.8, specular: 0}
  pane: {diffuse: 0.5, specular: 0, alpha_mode: blend, alpha: 0.4}

objects:
  - {name: floor, shape: rectangle, width: 8, height: 8, material: floor}
  - name: pane
    shape: mesh
    positions: [-1.5, -2, 1,  -0.5, -2, 1,  -0.5, 2, 1,  -1.5, 2, 1]
    indices: [0, 1, 2,  0, 2, 3]
    material: pane
