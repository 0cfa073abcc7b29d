# Included by both diamond_left.yaml and diamond_right.yaml: loaded once.
materials:
  common_mat:
    diffuse: [0.1, 0.2, 0.3]
objects:
  - name: common sphere
    shape: sphere
    material: common_mat
