# Overrides parts/base.yaml and includes a diamond of files that share parts/common.yaml.
include:
  - parts/base.yaml
  - parts/diamond_left.yaml
  - parts/diamond_right.yaml
camera:
  vertical_fov: 40     # replaces the horizontal_fov of base.yaml
film:
  spp: 16              # width and height stay those of base.yaml
objects:
  - name: tetra instance
    instance: tetra
    material: left_mat
