# The showcase: every analytic shape, both BRDFs (isotropic and anisotropic Cook-Torrance),
# a mirror, glass, and all three light types. `tools/quickstart render` renders it.
camera:
  eye: [0.4, 2.6, 7.8]
  look_at: [0, 0.7, 0]
  horizontal_fov: 55

film:
  width: 960
  height: 540
  spp: 4
  seed: 1

render:
  max_depth: 6
  background: [0.02, 0.025, 0.04]

ambient: [0.04, 0.04, 0.05]

lights:
  - type: point
    name: key
    position: [4, 6, 5]
    color: [1.0, 0.95, 0.88]
    attenuation: [1, 0, 0.012]
  - type: spot
    name: rim
    position: [-4, 5, -3]
    direction: [0.7, -0.9, 0.5]
    color: [0.5, 0.6, 1.0]
    spot_exponent: 6
  - type: directional
    name: fill
    direction: [0.3, -1, -0.6]
    color: 0.25

materials:
  floor:
    diffuse: [0.55, 0.55, 0.5]
    specular: 0.05
    shininess: 8
  glass:
    diffuse: 0
    specular: 0.6
    shininess: 500
    transmission: 1
    ior: 1.5
  mirror:
    diffuse: 0.02
    mirror: [0.9, 0.9, 0.92]
  gold:
    model: cook_torrance
    diffuse: [0.35, 0.25, 0.05]
    specular: [0.95, 0.75, 0.35]
    roughness: 0.2
    diffuse_fraction: 0.15
  brushed:
    model: cook_torrance
    diffuse: [0.3, 0.3, 0.32]
    specular: [0.9, 0.9, 0.9]
    roughness: [0.08, 0.5]
    diffuse_fraction: 0.2
  clay:
    diffuse: [0.75, 0.25, 0.15]
    specular: 0.25
    shininess: 30
  teal:
    diffuse: [0.1, 0.5, 0.45]
    specular: 0.4
    shininess: 90
  plastic:
    model: cook_torrance
    diffuse: [0.2, 0.3, 0.8]
    specular: 0.04
    roughness: 0.35
    diffuse_fraction: 0.8

objects:
  - name: floor
    shape: rectangle
    width: 30
    height: 30
    material: floor
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}     # +z normal to +y
  - name: glass ball
    shape: sphere
    radius: 0.8
    material: glass
    transform:
      - translate: [0.6, 0.8, 1.6]
  - name: mirror ball
    shape: sphere
    radius: 1.1
    material: mirror
    transform:
      - translate: [-1.0, 1.1, -1.2]
  - name: gold ring
    shape: torus
    major_radius: 0.6
    minor_radius: 0.2
    material: gold
    transform:
      - rotate: {axis: [1, 0, 0], angle: -70}
      - translate: [2.3, 0.75, 0.2]
  - name: brushed column
    shape: cylinder
    radius: 0.35
    height: 1.8
    material: brushed
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}     # axis +z to +y
      - translate: [1.3, 0, -1.6]
  - name: clay cone
    shape: cone
    radius: 0.5
    height: 1.2
    material: clay
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
      - translate: [-2.6, 0, 0.6]
  - name: teal box
    shape: box
    size: [0.9, 0.9, 0.9]
    material: teal
    transform:
      - translate: [-0.45, 0, -0.45]              # the box's corner sits at its origin
      - rotate: {axis: [0, 1, 0], angle: 30}
      - translate: [-1.3, 0, 1.9]
  - name: plastic egg
    shape: sphere
    radius: 0.4
    material: plastic
    transform:
      - scale: [1, 1.4, 1]                        # an ellipsoid (6.70)
      - translate: [3.0, 0.56, 1.8]
  - name: disk
    shape: disk
    radius: 0.5
    material: clay
    transform:
      - rotate: {axis: [0, 1, 0], angle: 35}
      - translate: [-3.4, 0.9, -1.5]
  - name: triangle
    shape: triangle
    p0: [2.6, 0.0, -2.2]
    p1: [3.8, 0.0, -1.4]
    p2: [3.1, 1.5, -1.9]
    material: teal
