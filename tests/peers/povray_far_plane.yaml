# The infinite plane against POV-Ray (tests/peers/povray_geometry.py): crossray's primary rays
# end at the far plane, so the export's id variant clips the plane there; the horizon is in view.
camera: {eye: [0, 1, 5], look_at: [0, 0.9, 0], far: 40}
film: {width: 160, height: 120}
objects:
  - {name: ground, shape: plane, transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {name: ball, shape: sphere, transform: [{translate: [0, 1, 0]}]}
