# A valid scene: every section but include and environment, no file references.
camera: {eye: [0, 1, 5], look_at: [0, 0, 0], horizontal_fov: 50}
film: {width: 32, height: 24, spp: 4}
render: {max_depth: 3, background: [0.1, 0.1, 0.2]}
ambient: 0.05
lights:
  - {type: point, position: [3, 5, 4], attenuation: [1, 0, 0.01]}
  - {type: spot, position: [0, 4, 0], direction: [0, -1, 0], spot_exponent: 8}
materials:
  clay: {diffuse: [0.8, 0.3, 0.2], specular: 0.3, shininess: 40}
  metal: {model: cook_torrance, specular: 0.9, roughness: [0.2, 0.4]}
definitions:
  tri: {shape: mesh, positions: [0, 0, 0, 1, 0, 0, 0, 1, 0], indices: [0, 1, 2]}
objects:
  - {shape: sphere, material: clay, transform: [translate: [0, 1, 0]]}
  - {instance: tri, material: metal, transform: [{rotate: {axis: [0, 0, 1], angle: 30}}]}
  - {shape: torus, major_radius: 1, minor_radius: 0.2}
