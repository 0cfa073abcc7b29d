# Three spheres on a floor: a diffuse one, a mirror and a glass ball, lit by a point light
# and a dim directional fill. Units are arbitrary; +y is up.
camera:
  eye: [0, 1.6, 6]
  look_at: [0, 0.8, 0]
  up: [0, 1, 0]
  horizontal_fov: 50          # degrees (the book's alpha, 5.27)

film:
  width: 640
  height: 480
  spp: 4                      # a 2 x 2 stratified grid per pixel

render:
  max_depth: 6
  background: [0.05, 0.06, 0.09]

ambient: 0.05

lights:
  - type: point
    name: key
    position: [3, 5, 4]
    color: [1, 0.95, 0.9]
    attenuation: [1, 0, 0.01]   # kc, kl, kq (7.3)
  - type: directional
    name: fill
    direction: [1, -1, -1]      # the way the light travels
    color: 0.25

materials:
  clay:
    diffuse: [0.8, 0.3, 0.2]
    specular: 0.3
    shininess: 40
  mirror:
    diffuse: 0.05
    specular: 0.8
    shininess: 200
    mirror: 0.9
  glass:
    diffuse: 0
    specular: 0.5
    shininess: 400
    mirror: 0.1
    transmission: 0.9
    ior: 1.5
  floor:
    diffuse: [0.6, 0.6, 0.55]

objects:
  - name: floor
    shape: mesh                 # a 20 x 20 square in the y = 0 plane, facing +y
    positions: [[-10, 0, 10], [10, 0, 10], [10, 0, -10], [-10, 0, -10]]
    indices: [[0, 1, 2], [0, 2, 3]]
    material: floor
  - name: clay ball
    shape: sphere
    radius: 0.8
    material: clay
    transform:
      - translate: [-1.8, 0.8, 0]
  - name: mirror ball
    shape: sphere
    material: mirror
    transform:
      - translate: [0, 1, -0.5]
  - name: glass ball
    shape: sphere
    radius: 0.7
    material: glass
    transform:
      - translate: [1.7, 0.7, 0.6]
