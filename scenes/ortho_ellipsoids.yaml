# An orthographic view of ellipsoids (spheres under non-uniform scale, 6.70) over a textured
# tile with per-vertex normals, shaded with the energy-normalized Lambert term.
camera:
  projection: orthographic
  eye: [4, 4, 4]
  look_at: [0, 0, 0]
  up: [0, 1, 0]
  ortho_width: 6             # the view rectangle is 6 wide and 6 * height / width tall
  near: 0.1
  far: 50

film:
  width: 512
  height: 512
  spp: 1

render:
  max_depth: 2
  shadows: true
  lambert: normalized        # D / pi instead of the book's D (7.6)
  tessellation: 24
  background: 1

lights:
  - type: point
    position: [-2, 5, 3]
    attenuation: [0, 0, 0.05]  # inverse square (7.3)
  - type: spot
    position: [3, 3, -3]
    direction: [-1, -1, 1]
    spot_exponent: 4
    color: [0.4, 0.5, 1]

materials:
  default:
    diffuse: 0.7
  red:
    diffuse: [0.9, 0.1, 0.1]
    specular: 0.5
    shininess: 64
  emitter:
    diffuse: 0
    emission: [2, 1.6, 1.2]

objects:
  - name: tile
    shape: mesh                # the default material: no 'material' key
    positions: [-3, 0, -3,  3, 0, -3,  3, 0, 3,  -3, 0, 3]   # the flat form works too
    indices: [0, 2, 1,  0, 3, 2]
    normals: [0, 1, 0,  0, 1, 0,  0, 1, 0,  0, 1, 0]
    uvs: [0, 0,  1, 0,  1, 1,  0, 1]
  - name: flat ellipsoid
    shape: sphere
    material: red
    tessellation: 48
    transform:
      - scale: [1.5, 0.5, 1]
      - rotate: {axis: [0, 1, 0], angle: 30}
      - translate: [0, 0.5, 0]
  - name: lamp
    shape: sphere
    radius: 0.3
    material: emitter
    transform:
      # Row-major as printed: a translation by (-2, 1.5, -1) in the last column.
      - matrix: [[1, 0, 0, -2],
                 [0, 1, 0, 1.5],
                 [0, 0, 1, -1],
                 [0, 0, 0, 1]]
