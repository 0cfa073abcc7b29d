# Bump mapping from a height map (7.29, 7.30): an egg-crate height field on a sphere and a torus,
# and a box whose flat height map must leave its shading unchanged. The analytic shapes give
# their own tangents (dP/ds) and handedness (7.40); the raster path's tessellation gets them by
# Listing 7.1.
camera:
  eye: [0, 2.2, 5.5]
  look_at: [0, 0.6, 0]
  up: [0, 1, 0]
  horizontal_fov: 50

film:
  width: 640
  height: 400
  spp: 4

render:
  max_depth: 2
  background: [0.08, 0.08, 0.1]

ambient: 0.08

lights:
  - type: point
    name: key
    position: [-3, 4, 4]
    color: [1, 0.95, 0.9]
    attenuation: [1, 0, 0.01]
  - type: directional
    name: rim
    direction: [1, -0.5, -1]
    color: 0.3

materials:
  bumpy_clay:
    diffuse: [0.75, 0.35, 0.25]
    specular: 0.4
    shininess: 60
    height_map:
      file: textures/bumps.png
      uv_scale: [4, 2]
    bump_scale: 2
  bumpy_metal:
    model: cook_torrance
    diffuse: [0.3, 0.3, 0.35]
    specular: [0.9, 0.85, 0.6]
    roughness: 0.25
    diffuse_fraction: 0.3
    height_map:
      file: textures/bumps.png
      uv_scale: [6, 2]
    bump_scale: 2
  flat:
    diffuse: [0.3, 0.5, 0.7]
    specular: 0.2
    shininess: 30
    height_map: textures/flat_height.png
  floor:
    diffuse: [0.5, 0.5, 0.45]

objects:
  - name: floor
    shape: rectangle
    width: 12
    height: 12
    material: floor
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
  - name: sphere
    shape: sphere
    radius: 0.8
    material: bumpy_clay
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
      - translate: [-1.5, 0.8, 0]
  - name: torus
    shape: torus
    major_radius: 0.7
    minor_radius: 0.28
    material: bumpy_metal
    transform:
      - rotate: {axis: [1, 0, 0], angle: -60}
      - translate: [0.6, 0.75, 0.3]
  - name: flat box
    shape: box
    size: [0.7, 0.7, 0.7]
    material: flat
    transform:
      - rotate: {axis: [0, 1, 0], angle: 30}
      - translate: [1.6, 0, -1.2]
