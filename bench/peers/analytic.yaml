# The analytic benchmark scene against POV-Ray 3.7 (bench/peers/analytic_vs_povray.py): every
# analytic shape, a glass and a mirror sphere on a slab, two point lights, Blinn-Phong, 3 x 3
# samples per pixel, camera ray + 5 bounces. The benchmark gives POV-Ray this scene through
# `crossray export` (docs/export.md, "POV-Ray 3.7"): all of it exactly but the glass sphere's
# shadow, which POV-Ray filters through the glass.
camera:
  eye: [0, 3, 9.5]
  look_at: [0, 0.7, 0]
  horizontal_fov: 50

film:
  width: 1920
  height: 1440
  spp: 9

render:
  max_depth: 5
  # POV-Ray's adc_bailout in the export: 1/255.
  ray_weight_cutoff: 0.00392156862745098
  # The faster way to the torus's first root (POV-Ray's own torus solver is not the book's
  # either); this scene's image is bit-identical to the closed forms'.
  torus_roots: bracketed

ambient: 0.05

lights:
  - {type: point, position: [-4, 6, 5], color: 0.8}
  - {type: point, position: [5, 4, 3], color: 0.5}

materials:
  ground: {diffuse: 0.6}
  slab: {diffuse: [0.7, 0.7, 0.65], specular: 0.2, shininess: 30}
  red: {diffuse: [0.85, 0.3, 0.25], specular: 0.4, shininess: 60}
  blue: {diffuse: [0.25, 0.6, 0.85], specular: 0.4, shininess: 60}
  yellow: {diffuse: [0.9, 0.75, 0.3], specular: 0.4, shininess: 60}
  green: {diffuse: [0.4, 0.8, 0.4], specular: 0.4, shininess: 60}
  mirror: {diffuse: 0.05, specular: 0.8, shininess: 200, mirror: 0.9}
  glass: {diffuse: 0, specular: 0.5, shininess: 400, transmission: 1, ior: 1.5}

# Object ids count from 1 in this order; the export's id variant gives the same ids.
objects:
  - {name: ground, shape: rectangle, width: 16, height: 12, material: ground,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: slab, shape: box, size: [4, 0.3, 2], material: slab,
     transform: [{translate: [-2, 0, 0.8]}]}
  - {name: glass sphere, shape: sphere, radius: 0.6, material: glass,
     transform: [{translate: [-0.9, 0.9, 1.8]}]}
  - {name: mirror sphere, shape: sphere, radius: 0.6, material: mirror,
     transform: [{translate: [0.9, 0.9, 1.8]}]}
  - {name: sphere, shape: sphere, radius: 0.5, material: red,
     transform: [{translate: [-3.1, 0.5, 1.7]}]}
  - {name: box, shape: box, size: [0.9, 0.9, 0.9], material: yellow,
     transform: [{rotate: {axis: [0, 1, 0], angle: 30}}, {translate: [-3.6, 0, -0.5]}]}
  - {name: cylinder, shape: cylinder, radius: 0.45, height: 1.3, material: blue,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [-2, 0, -1.2]}]}
  - {name: cone, shape: cone, radius: 0.5, height: 1.4, material: green,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [-0.4, 0, -2]}]}
  - {name: torus, shape: torus, major_radius: 0.6, minor_radius: 0.2, material: yellow,
     transform: [{translate: [1.4, 0.85, -1.4]}]}
  - {name: disk, shape: disk, radius: 0.55, material: red,
     transform: [{translate: [3, 0.8, -0.6]}]}
  - {name: rectangle, shape: rectangle, width: 1.2, height: 0.9, material: blue,
     transform: [{rotate: {axis: [0, 1, 0], angle: -25}}, {translate: [3.2, 0.55, 1.6]}]}
  - {name: triangle, shape: triangle, p0: [2, 0, -2.6], p1: [3.2, 0, -2.9], p2: [2.6, 1.5, -2.8],
     material: green}
