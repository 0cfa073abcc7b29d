# Cook-Torrance materials shared by scenes that include this file.
materials:
  brushed_gold:
    model: cook_torrance
    diffuse: [0.3, 0.2, 0.05]
    specular: [0.9, 0.7, 0.3]        # normal-incidence reflectance; eta per channel (7.70)
    roughness: [0.15, 0.45]          # anisotropic Beckmann m_x, m_y (7.72)
    diffuse_fraction: 0.2            # k (7.53)
  satin_blue:
    model: cook_torrance
    diffuse: [0.1, 0.2, 0.6]
    specular: 0.04
    roughness: 0.3                   # isotropic Beckmann m (7.71)
    diffuse_fraction: 0.7
  stage:
    diffuse: 0.5
