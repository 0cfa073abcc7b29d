# The book's spot light (7.4): max(-R.L, 0)^p / (kc + kl d + kq d^2), no cutoff angle.
# Three spots with exponents 2, 12 and 60 side by side, and a point light with linear and
# quadratic attenuation (7.3) on the back wall.
camera:
  eye: [0, 4, 9]
  look_at: [0, 0.5, 0]
  horizontal_fov: 55

film:
  width: 720
  height: 405
  spp: 1

lights:
  - {type: spot, name: wide,   position: [-3, 4, 0], direction: [0, -1, 0], spot_exponent: 2,
     color: [1, 0.6, 0.3], attenuation: [1, 0, 0.02]}
  - {type: spot, name: medium, position: [0, 4, 0],  direction: [0, -1, 0], spot_exponent: 12,
     color: [0.4, 1, 0.4], attenuation: [1, 0, 0.02]}
  - {type: spot, name: narrow, position: [3, 4, 0],  direction: [0, -1, 0], spot_exponent: 60,
     color: [0.4, 0.5, 1], attenuation: [1, 0, 0.02]}
  - {type: point, name: wall, position: [0, 2, -2.5], color: 0.8, attenuation: [0.2, 0.3, 0.4]}

materials:
  matte: {diffuse: 0.75}
  shiny: {diffuse: 0.3, specular: 0.6, shininess: 120}

objects:
  - {name: floor, shape: rectangle, width: 14, height: 8, material: matte,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: back wall, shape: rectangle, width: 14, height: 6, material: matte,
     transform: [{translate: [0, 3, -3]}]}
  - {name: ball left, shape: sphere, radius: 0.5, material: shiny,
     transform: [{translate: [-3, 0.5, 1]}]}
  - {name: ball middle, shape: sphere, radius: 0.5, material: shiny,
     transform: [{translate: [0, 0.5, 1]}]}
  - {name: ball right, shape: sphere, radius: 0.5, material: shiny,
     transform: [{translate: [3, 0.5, 1]}]}
