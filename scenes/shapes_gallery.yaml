# Every analytic shape in its book object space (section 6.2), placed by transforms, with one
# Blinn-Phong material each, under a directional and a point light. A mesh from a PLY file
# and an inline mesh stand at the back.
camera:
  eye: [0, 5, 10]
  look_at: [0, 0.6, 0]
  vertical_fov: 35

film:
  width: 800
  height: 450
  spp: 4

ambient: 0.05

lights:
  - {type: directional, direction: [-0.4, -1, -0.6], color: 0.8}
  - {type: point, position: [-3, 4, 4], color: 0.6, attenuation: [1, 0, 0.02]}

materials:
  ground: {diffuse: [0.45, 0.47, 0.5]}
  a: {diffuse: [0.85, 0.3, 0.25], specular: 0.4, shininess: 60}
  b: {diffuse: [0.25, 0.6, 0.85], specular: 0.4, shininess: 60}
  c: {diffuse: [0.9, 0.75, 0.3], specular: 0.4, shininess: 60}
  d: {diffuse: [0.4, 0.8, 0.4], specular: 0.4, shininess: 60}

objects:
  - {name: ground, shape: rectangle, width: 20, height: 12, material: ground,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: sphere, shape: sphere, radius: 0.6, material: a, transform: [{translate: [-3.6, 0.6, 1]}]}
  - {name: ellipsoid, shape: sphere, radius: 0.5, material: b,
     transform: [{scale: [1.4, 0.7, 0.8]}, {translate: [-1.8, 0.35, 1.2]}]}
  - {name: box, shape: box, size: [1, 0.8, 0.9], material: c,
     transform: [{rotate: {axis: [0, 1, 0], angle: 25}}, {translate: [-0.4, 0, 0.8]}]}
  - {name: cylinder, shape: cylinder, radius: 0.45, height: 1.2, material: d,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [1.3, 0, 1]}]}
  - {name: open cylinder, shape: cylinder, radius: 0.4, height: 0.7, capped: false, material: a,
     transform: [{rotate: {axis: [1, 0, 0], angle: -60}}, {translate: [3.3, 0.45, 1.2]}]}
  - {name: cone, shape: cone, radius: 0.5, height: 1.3, material: b,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [-3.2, 0, -1.5]}]}
  - {name: torus, shape: torus, major_radius: 0.55, minor_radius: 0.2, material: c,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [-1.4, 0.2, -1.4]}]}
  - {name: standing torus, shape: torus, major_radius: 0.5, minor_radius: 0.15, material: d,
     transform: [{translate: [0.3, 0.65, -1.6]}]}
  - {name: disk, shape: disk, radius: 0.55, material: a,
     transform: [{rotate: {axis: [0, 1, 0], angle: -30}}, {translate: [2.0, 0.7, -1.5]}]}
  - {name: triangle, shape: triangle, p0: [3.2, 0, -2.2], p1: [4.4, 0, -1.6], p2: [3.8, 1.4, -2.0],
     material: b}
  - {name: tetrahedron, shape: mesh, file: meshes/tetrahedron.ply, material: c,
     transform: [{scale: 0.8}, {translate: [-0.2, 0, -3.2]}]}
  - name: quad
    shape: mesh
    positions: [[0, 0, 0], [1.2, 0, 0], [1.2, 1.0, 0], [0, 1.0, 0]]
    indices: [[0, 1, 2], [0, 2, 3]]
    material: d
    transform: [{rotate: {axis: [0, 1, 0], angle: 20}}, {translate: [1.3, 0, -3.4]}]
