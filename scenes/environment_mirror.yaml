# An environment-lit mirror sphere: an equirectangular HDR sky (converted to a cube map,
# Table 7.1) as the background and as what the mirror and the glass reflect. The ray tracer also
# sees the other objects in the mirror; the raster path reflects only the environment
# (docs/pipelines.md).
camera:
  eye: [0, 1.2, 5]
  look_at: [0, 0.9, 0]
  up: [0, 1, 0]
  horizontal_fov: 55

film:
  width: 640
  height: 400
  spp: 4

render:
  max_depth: 4

environment:
  equirect: textures/sky.hdr
  intensity: 1

ambient: 0.1

lights:
  - type: directional
    name: sun                     # along the sky image's sun
    direction: [-0.4096, -0.5736, 0.7094]
    color: [1.2, 1.1, 0.95]

materials:
  chrome:
    diffuse: 0.02
    specular: 0.6
    shininess: 300
    mirror: [0.9, 0.9, 0.92]
  checker:
    diffuse: 0.9
    diffuse_map:
      file: textures/checker.png
      uv_scale: 4
  clay:
    diffuse: [0.7, 0.3, 0.2]
    specular: 0.2
    shininess: 30

objects:
  - name: floor
    shape: disk
    radius: 4
    material: checker
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
  - name: mirror ball
    shape: sphere
    radius: 0.9
    material: chrome
    transform:
      - translate: [0, 0.9, 0]
  - name: clay box
    shape: box
    size: [0.6, 0.6, 0.6]
    material: clay
    transform:
      - rotate: {axis: [0, 1, 0], angle: 20}
      - translate: [1.3, 0, 0.6]
