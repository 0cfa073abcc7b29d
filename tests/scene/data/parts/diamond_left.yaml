include: [common.yaml]
materials:
  left_mat:
    diffuse: 0.9
