# Total internal reflection: the camera is inside a block of water (eta 1.33) looking up at
# its surface. Rays that meet the surface closer to the normal than the critical angle
# asin(1/1.33) = 48.75 degrees leave into the sky (Snell's window); the others are reflected
# totally (6.96 has a negative radicand) and show the sea floor mirrored in the surface.
# Every refractive object is surrounded by air (ior 1): the camera starts inside the water,
# so its rays leave the water when they first meet the surface from inside.
camera:
  eye: [0, -2.4, 5]
  look_at: [0, -0.6, -2]
  horizontal_fov: 70

film:
  width: 640
  height: 400
  spp: 4

render:
  max_depth: 8
  background: [0.45, 0.65, 0.95]       # the sky above the surface

ambient: 0.08

lights:
  - {type: point, name: lamp, position: [0, -1.5, 1], color: [1.0, 0.95, 0.8],
     attenuation: [1, 0, 0.05]}

materials:
  water:
    diffuse: 0
    transmission: [0.85, 0.95, 1.0]
    ior: 1.33
  sand:  {diffuse: [0.75, 0.65, 0.45]}
  red:   {diffuse: [0.8, 0.15, 0.1], specular: 0.3, shininess: 40}
  green: {diffuse: [0.1, 0.7, 0.2]}
  blue:  {diffuse: [0.15, 0.2, 0.85]}

objects:
  - name: water
    shape: box
    size: [40, 5, 40]
    material: water
    transform:
      - translate: [-20, -5, -20]        # the surface is the plane y = 0
  - {name: sea floor, shape: rectangle, width: 30, height: 30, material: sand,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [0, -4.5, 0]}]}
  - {name: red pillar, shape: cylinder, radius: 0.3, height: 3.5, material: red,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {translate: [-2, -4.5, -3]}]}
  - {name: green pillar, shape: box, size: [0.6, 2.5, 0.6], material: green,
     transform: [{translate: [1.5, -4.5, -4]}]}
  - {name: blue ball, shape: sphere, radius: 0.7, material: blue,
     transform: [{translate: [0.2, -3.2, -1.5]}]}
