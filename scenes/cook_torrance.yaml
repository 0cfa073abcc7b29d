# Cook-Torrance (7.81) with the book's Beckmann distribution. Front row: isotropic slopes
# m = 0.1, 0.25, 0.45, 0.6 (Fig. 7.21 uses 0.25 and 0.6). Back row: tori with anisotropic
# slopes (7.72), m_x along the tube's u direction, m_y across it, and swapped.
camera:
  eye: [0, 3.2, 7]
  look_at: [0, 0.6, 0]
  horizontal_fov: 50

film:
  width: 800
  height: 450
  spp: 4

ambient: 0.03

lights:
  - {type: point, position: [3, 5, 5], color: 1.2, attenuation: [1, 0, 0.01]}
  - {type: directional, direction: [-0.5, -0.6, -1], color: 0.3}

materials:
  floor: {diffuse: 0.4}
  copper_010: {model: cook_torrance, diffuse: [0.4, 0.15, 0.08], specular: [0.95, 0.64, 0.54],
               roughness: 0.10, diffuse_fraction: 0.1}
  copper_025: {model: cook_torrance, diffuse: [0.4, 0.15, 0.08], specular: [0.95, 0.64, 0.54],
               roughness: 0.25, diffuse_fraction: 0.1}
  copper_045: {model: cook_torrance, diffuse: [0.4, 0.15, 0.08], specular: [0.95, 0.64, 0.54],
               roughness: 0.45, diffuse_fraction: 0.1}
  copper_060: {model: cook_torrance, diffuse: [0.4, 0.15, 0.08], specular: [0.95, 0.64, 0.54],
               roughness: 0.60, diffuse_fraction: 0.1}
  brushed_along: {model: cook_torrance, diffuse: 0.2, specular: 0.9, roughness: [0.05, 0.4],
                  diffuse_fraction: 0.1}
  brushed_across: {model: cook_torrance, diffuse: 0.2, specular: 0.9, roughness: [0.4, 0.05],
                   diffuse_fraction: 0.1}

objects:
  - {name: floor, shape: rectangle, width: 20, height: 20, material: floor,
     transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: m 0.10, shape: sphere, radius: 0.6, material: copper_010, transform: [{translate: [-2.4, 0.6, 1]}]}
  - {name: m 0.25, shape: sphere, radius: 0.6, material: copper_025, transform: [{translate: [-0.8, 0.6, 1]}]}
  - {name: m 0.45, shape: sphere, radius: 0.6, material: copper_045, transform: [{translate: [0.8, 0.6, 1]}]}
  - {name: m 0.60, shape: sphere, radius: 0.6, material: copper_060, transform: [{translate: [2.4, 0.6, 1]}]}
  - {name: torus along, shape: torus, major_radius: 0.7, minor_radius: 0.25, material: brushed_along,
     transform: [{rotate: {axis: [1, 0, 0], angle: -60}}, {translate: [-1.2, 0.9, -1.2]}]}
  - {name: torus across, shape: torus, major_radius: 0.7, minor_radius: 0.25, material: brushed_across,
     transform: [{rotate: {axis: [1, 0, 0], angle: -60}}, {translate: [1.2, 0.9, -1.2]}]}
