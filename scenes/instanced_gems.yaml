# One octahedron mesh (read once from meshes/octahedron.obj) placed five times, with
# materials from an included file, under a spot light.
include:
  - common/gem_materials.yaml

camera:
  eye: [0, 3, 7]
  look_at: [0, 0.5, 0]
  vertical_fov: 40           # degrees; converted with the film aspect (5.28)

film:
  width: 800
  height: 450
  spp: 9
  seed: 7

ambient: [0.02, 0.02, 0.03]

lights:
  - type: spot
    position: [0, 6, 2]
    direction: [0, -1, -0.3]   # the beam axis R (7.4)
    spot_exponent: 12
    intensity: 1.5
  - type: directional
    direction: [-0.5, -1, -0.2]
    color: 0.2

definitions:
  gem:
    shape: mesh
    file: meshes/octahedron.obj

objects:
  - name: stage
    shape: sphere              # a huge sphere whose top serves as the floor
    radius: 100
    material: stage
    transform:
      - translate: [0, -100, 0]
  - instance: gem
    material: brushed_gold
    transform:
      - scale: [0.6, 1, 0.6]
      - translate: [0, 1, 0]
  - instance: gem
    material: satin_blue
    transform:
      - scale: 0.5
      - rotate: {axis: [0, 1, 0], angle: 45}
      - translate: [-2, 0.5, 0]
  - instance: gem
    material: satin_blue
    transform:
      - scale: 0.5
      - quaternion: [0.9238795, 0, 0.3826834, 0]   # 45 degrees about +y, [w, x, y, z]
      - translate: [2, 0.5, 0]
  - instance: gem
    material: brushed_gold
    transform:
      - scale: 0.35
      - rotate: {axis: [1, 0, 0], angle: 90}
      - translate: [-1, 0.35, 1.5]
  - instance: gem
    material: brushed_gold
    transform:
      - scale: 0.35
      - translate: [1, 0.35, 1.5]
