# Direct lighting against Mitsuba 3 (tests/peers/mitsuba_direct.py): only what both renderers
# compute with the same physics. Normalized Lambert (D/pi (N.L), Mitsuba's diffuse BSDF), no
# specular, no ambient, no mirrors; the point light falls off by the inverse square (kc = kl =
# 0), so `crossray export` writes every element exactly (it notes no approximation).
camera: {eye: [0, 2.2, 6], look_at: [0, 0.6, 0], horizontal_fov: 45}
film: {width: 96, height: 72, spp: 1}
render: {lambert: normalized, max_depth: 0}
lights:
  - {type: point, name: key, position: [2.5, 4, 3], color: [30, 24, 18], attenuation: [0, 0, 1]}
  - {type: directional, name: sky, direction: [-0.4, -1, -0.3], color: [0.5, 0.6, 0.9]}
materials:
  red: {diffuse: [0.8, 0.3, 0.2], specular: 0}
  floor: {diffuse: 0.7, specular: 0}
  blue: {diffuse: [0.2, 0.4, 0.8], specular: 0}
objects:
  - {name: ball, shape: sphere, radius: 0.8, material: red, transform: [translate: [-0.6, 0.8, 0]]}
  - {name: crate, shape: box, size: [0.9, 0.9, 0.9], material: blue,
     transform: [{rotate: {axis: [0, 1, 0], angle: 30}}, translate: [0.7, 0, 0.4]]}
  - {name: ground, shape: rectangle, width: 10, height: 10, material: floor,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
