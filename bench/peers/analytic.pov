// The analytic benchmark scene of bench/peers/analytic.yaml, by hand in POV-Ray 3.7's SDL.
// POV-Ray's frame is left-handed (x right, y up, z into the screen): every z of the crossray
// scene is negated here, and so are rotation angles about x and y (a mirror in z turns
// R_x(a) and R_y(a) into R_x(-a) and R_y(-a); R_z(a) stays). `angle` is the horizontal field
// of view and `right` carries the aspect, as crossray's horizontal_fov does.
//
// +A0.0 +AM1 +R3: 3 x 3 samples per pixel. Declare=IdPass=1: every object in a flat colour
// rgb <id/255, 0, 0> (the crossray id AOV's object id), for the coverage comparison; render
// that pass with -A, File_Gamma=1.0 and an 8-bit output so the colours come out exact.
#version 3.7;

#ifndef (IdPass)
  #declare IdPass = 0;
#end

global_settings {
  assumed_gamma 1.0
  ambient_light rgb 1
  max_trace_level 6  // the camera ray + 5 bounces: crossray's render.max_depth 5
  adc_bailout 1/255  // crossray's render.ray_weight_cutoff
}

background { rgb 0 }

camera {
  perspective
  location <0, 3, -9.5>
  look_at <0, 0.7, 0>
  right x * image_width / image_height
  up y
  angle 50
}

light_source { <-4, 6, -5>, rgb 0.8 }
light_source { <5, 4, -3>, rgb 0.5 }

// Blinn-Phong as crossray's: ambient 0.05 D, diffuse D (N.L), specular S (N.H)^m
// (POV-Ray's roughness is 1/m).
#macro Plain(D, S, M)
  texture {
    pigment { rgb D }
    finish { ambient 0.05 diffuse 1 specular S roughness 1 / M }
  }
#end

#declare Ground = texture { pigment { rgb 0.6 } finish { ambient 0.05 diffuse 1 specular 0 } };
#declare Slab = Plain(<0.7, 0.7, 0.65>, 0.2, 30)
#declare Red = Plain(<0.85, 0.3, 0.25>, 0.4, 60)
#declare Blue = Plain(<0.25, 0.6, 0.85>, 0.4, 60)
#declare Yellow = Plain(<0.9, 0.75, 0.3>, 0.4, 60)
#declare Green = Plain(<0.4, 0.8, 0.4>, 0.4, 60)
#declare Mirror = texture {
  pigment { rgb 0.05 }
  finish { ambient 0.05 diffuse 1 specular 0.8 roughness 1 / 200 reflection 0.9 }
};
// crossray's transmission 1 with the exact Fresnel split (7.68) between the two rays.
#declare Glass = texture {
  pigment { rgbt 1 }
  finish {
    ambient 0 diffuse 0 specular 0.5 roughness 1 / 400
    reflection { 0, 1 fresnel on }
    conserve_energy
  }
};

#macro Looks(Id, Texture)
  #if (IdPass)
    texture { pigment { rgb <Id / 255, 0, 0> } finish { ambient 1 diffuse 0 } }
  #else
    texture { Texture }
  #end
#end

// Ids 1..12 in the order of analytic.yaml's objects.
polygon {  // ground: rectangle 16 x 12, turned to lie in y = 0
  5, <-8, 0, -6>, <8, 0, -6>, <8, 0, 6>, <-8, 0, 6>, <-8, 0, -6>
  Looks(1, Ground)
}
box { <-2, 0, -0.8>, <2, 0.3, -2.8> Looks(2, Slab) }
sphere {  // glass
  <-0.9, 0.9, -1.8>, 0.6
  Looks(3, Glass)
  interior { ior 1.5 }
}
sphere { <0.9, 0.9, -1.8>, 0.6 Looks(4, Mirror) }
sphere { <-3.1, 0.5, -1.7>, 0.5 Looks(5, Red) }
box { <0, 0, 0>, <0.9, 0.9, -0.9> rotate y * -30 translate <-3.6, 0, 0.5> Looks(6, Yellow) }
cylinder { <-2, 0, 1.2>, <-2, 1.3, 1.2>, 0.45 Looks(7, Blue) }
cone { <-0.4, 0, 2>, 0.5, <-0.4, 1.4, 2>, 0 Looks(8, Green) }
torus { 0.6, 0.2 rotate x * 90 translate <1.4, 0.85, 1.4> Looks(9, Yellow) }
disc { <3, 0.8, 0.6>, <0, 0, -1>, 0.55 Looks(10, Red) }
polygon {  // rectangle 1.2 x 0.9 in z = 0, turned about y
  5, <-0.6, -0.45, 0>, <0.6, -0.45, 0>, <0.6, 0.45, 0>, <-0.6, 0.45, 0>, <-0.6, -0.45, 0>
  rotate y * 25 translate <3.2, 0.55, -1.6>
  Looks(11, Blue)
}
triangle { <2, 0, 2.6>, <3.2, 0, 2.9>, <2.6, 1.5, 2.8> Looks(12, Green) }
