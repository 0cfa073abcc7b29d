# scenes/three_spheres.yaml (mirror, glass, a mesh floor, two lights) at 160 x 120: small
# enough that the install test's four traces of it take a fraction of a second each.
include: [../../scenes/three_spheres.yaml]
film: {width: 160, height: 120}
