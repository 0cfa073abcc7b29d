# Direct lighting as POV-Ray and crossray both model it (tests/peers/povray_direct.py): the
# book's Lambert term, the ambient term and Blinn's specular with grey colours; a directional
# light, a point light with linear attenuation and spots (7.4) with exponents 12 and 0, one
# with quadratic attenuation, which POV-Ray's fade and tightness give exactly
# (docs/export.md); shadows, no recursion. Every value stays below 1 so POV-Ray's 16-bit
# output does not clip.
camera: {eye: [0, 2.5, 7], look_at: [0, 0.6, 0], horizontal_fov: 45}
film: {width: 160, height: 120}
render: {max_depth: 0}
ambient: 0.08
lights:
  - {type: spot, position: [-3, 5, 4], direction: [3, -5, -4], spot_exponent: 12, color: 0.35}
  - {type: point, position: [3, 3, 3], color: 0.3, attenuation: [1, 0.3, 0]}
  - {type: spot, position: [2, 4, 2], direction: [-2, -4, -2], spot_exponent: 0, color: 0.1, attenuation: [1, 0, 0.1]}
  - {type: directional, direction: [0.5, -1, -0.4], color: 0.3}
materials:
  floor: {diffuse: [0.5, 0.55, 0.6], specular: 0.1, shininess: 8}
  red: {diffuse: [0.7, 0.25, 0.2], specular: 0.3, shininess: 40}
  blue: {diffuse: [0.2, 0.4, 0.7], specular: 0.2, shininess: 120}
objects:
  - {name: floor, shape: rectangle, width: 10, height: 8, material: floor,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ball, shape: sphere, radius: 0.8, material: red, transform: [{translate: [-1, 0.8, 0]}]}
  - {name: block, shape: box, size: [1, 1.2, 1], material: blue,
     transform: [{rotate: {axis: [0, 1, 0], angle: 30}}, {translate: [0.9, 0, -0.3]}]}
  - {name: ring, shape: torus, major_radius: 0.5, minor_radius: 0.15, material: red,
     transform: [{translate: [0.2, 0.8, 1.6]}]}
