# A base scene that variant.yaml includes and overrides key by key.
camera:
  eye: [0, 0, 10]
  horizontal_fov: 30
film:
  width: 320
  height: 240
  spp: 4
materials:
  shared:
    diffuse: 0.5
definitions:
  tetra:
    shape: mesh
    file: ../meshes/tetra.obj   # relative to this file's folder, not the includer's
lights:
  - type: point
    position: [0, 5, 0]
objects:
  - name: base sphere
    shape: sphere
    material: shared
