# Refraction and total internal reflection. Left: a glass ball (eta 1.5) in front of coloured
# pillars. Right: a slab of water (eta 1.33) seen from below at a grazing angle: beyond the
# critical angle asin(1/1.33) = 48.75 degrees the underside of the surface is a mirror.
camera:
  eye: [0.0, -1.2, 6.5]
  look_at: [0.0, 0.4, 0]
  horizontal_fov: 60

film:
  width: 640
  height: 400
  spp: 4

render:
  max_depth: 8
  background: [0.3, 0.45, 0.7]          # sky seen through the water

ambient: 0.05

lights:
  - type: directional
    direction: [-0.3, -1, -0.4]
    color: 0.9
  - type: point
    position: [0, -3, 4]
    color: 0.6
    attenuation: [1, 0, 0.02]

materials:
  glass:
    diffuse: 0
    specular: 0.8
    shininess: 800
    transmission: 1
    ior: 1.5
  water:
    diffuse: 0
    transmission: [0.9, 0.97, 1.0]
    ior: 1.33
  red:   {diffuse: [0.8, 0.15, 0.1]}
  green: {diffuse: [0.1, 0.7, 0.2]}
  blue:  {diffuse: [0.15, 0.2, 0.85]}
  sand:  {diffuse: [0.7, 0.6, 0.4]}

objects:
  - name: water slab
    shape: box
    size: [8, 0.6, 6]
    material: water
    transform:
      - translate: [-0.5, 1.6, -4]
  - name: glass ball
    shape: sphere
    radius: 0.8
    material: glass
    transform:
      - translate: [-1.6, 0.2, 1.5]
  - {name: red pillar, shape: box, size: [0.4, 2.5, 0.4], material: red,
     transform: [{translate: [-2.8, -1.5, -0.5]}]}
  - {name: green pillar, shape: box, size: [0.4, 2.5, 0.4], material: green,
     transform: [{translate: [-1.8, -1.5, -0.8]}]}
  - {name: blue pillar, shape: box, size: [0.4, 2.5, 0.4], material: blue,
     transform: [{translate: [-0.8, -1.5, -0.5]}]}
  - name: ball under water
    shape: sphere
    radius: 0.5
    material: sand
    transform:
      - translate: [2.0, 0.6, -1.0]
  - name: floor
    shape: rectangle
    width: 20
    height: 20
    material: sand
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
      - translate: [0, -1.5, 0]
