# The glTF round trip's scene (tests/peers/gltf_reimport.sh): everything in it is what glTF
# expresses exactly, so `crossray export --strict` accepts it and its export must render the
# same image. The normal-mapped tiles are glTF metallic-roughness already; the lights use
# glTF's inverse-square falloff (attenuation 0, 0, kq) and KHR_lights_punctual's cone, with
# colours above 1 (the intensity carries them); no ambient term, no background.
camera:
  eye: [0, 3.2, 3.4]
  look_at: [0, 0, 0.1]
  up: [0, 1, 0]
  vertical_fov: 45

film:
  width: 640
  height: 400

lights:
  - {type: point, name: key, position: [-3.5, 1.2, 0.5], color: [14, 13, 12],
     attenuation: [0, 0, 1]}
  - {type: spot, name: cone, position: [1, 3, 1], direction: [-0.2, -1, -0.3],
     inner_cone_angle: 15, outer_cone_angle: 35, color: 6, attenuation: [0, 0, 0.5]}
  - {type: directional, name: fill, direction: [0.3, -1, -0.4], color: 0.25}

objects:
  - name: tiles
    gltf: ../../scenes/models/normal_tiles.gltf
