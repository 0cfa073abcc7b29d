# A checkerboard floor seen at grazing angles, and a checkered sphere: the texture level of
# detail (7.20). The ray tracer picks its MIP levels from ray differentials, the rasterizer from
# GL's derivatives; far away on the floor both blur to the average grey instead of aliasing.
camera:
  eye: [0, 0.6, 4]
  look_at: [0, 0.25, -4]
  up: [0, 1, 0]
  horizontal_fov: 60

film:
  width: 640
  height: 360
  spp: 4

render:
  max_depth: 2
  background: [0.55, 0.65, 0.8]

ambient: 0.15

lights:
  - type: directional
    name: sun
    direction: [-0.4, -1, -0.6]
    color: 0.9

materials:
  floor:
    diffuse: 1
    diffuse_map:
      file: textures/checker.png
      uv_scale: 12              # the 8 x 8 board repeated 12 times across the floor
  ball:
    diffuse: 1
    specular: 0.3
    shininess: 60
    diffuse_map:
      file: textures/checker.png
      uv_scale: [2, 1]
      wrap: [repeat, clamp]

objects:
  - name: floor
    shape: rectangle            # in the xy-plane, turned to face +y
    width: 40
    height: 40
    material: floor
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}
      - translate: [0, 0, -14]
  - name: ball
    shape: sphere
    radius: 0.6
    material: ball
    transform:
      - rotate: {axis: [1, 0, 0], angle: -90}   # the sphere's pole axis (z) up
      - translate: [0.9, 0.6, 0]
