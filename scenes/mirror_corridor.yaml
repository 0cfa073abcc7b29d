# Two parallel mirrors facing each other: the recursion depth limit (render.max_depth) is
# visible as the number of nested reflections, seen at an angle through the gap.
camera:
  eye: [0.9, 1.6, 6]
  look_at: [-0.5, 0.8, 0]
  horizontal_fov: 50

film:
  width: 640
  height: 360
  spp: 4

render:
  max_depth: 10

ambient: 0.05

lights:
  - {type: point, position: [0, 3, 3], color: 1, attenuation: [1, 0.1, 0]}

materials:
  mirror: {diffuse: 0.03, mirror: 0.85}
  floor: {diffuse: [0.5, 0.45, 0.4]}
  red: {diffuse: [0.8, 0.1, 0.1], specular: 0.3, shininess: 40}

objects:
  - {name: left mirror, shape: rectangle, width: 8, height: 3, material: mirror,
     transform: [{rotate: {axis: [0, 1, 0], angle: 90}}, {translate: [-1.2, 1.5, 0]}]}
  - {name: right mirror, shape: rectangle, width: 8, height: 3, material: mirror,
     transform: [{rotate: {axis: [0, 1, 0], angle: -90}}, {translate: [1.2, 1.5, 0]}]}
  - {name: floor, shape: rectangle, width: 3, height: 8, material: floor,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ball, shape: sphere, radius: 0.35, material: red, transform: [{translate: [0.3, 0.35, 0.5]}]}
  - {name: cone, shape: cone, radius: 0.3, height: 0.9, material: red,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [-0.4, 0, -1]}]}
