// flipaa corpus: tiny HDR highlights and emitters.  Sub-pixel emitters
// brighter than white and pin-point specular highlights on dark spheres:
// a single sample decides whether a pixel is black or clipped white.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 0, -10> look_at <0, 0, 0> right x*image_width/image_height angle 40 }
background { rgb 0 }
light_source { <10, 10, -10> rgb 3 }

#declare R = seed(7);
#declare N = 0;
#while (N < 60)
  sphere { <rand(R)*7 - 3.5, rand(R)*5 - 2.5, rand(R)*2>, 0.008 + 0.01*rand(R)
    pigment { rgb <1, 0.9, 0.7> } finish { ambient 0 diffuse 0 emission 6 + 20*rand(R) } }
  #declare N = N + 1;
#end
#declare N = 0;
#while (N < 12)
  sphere { <mod(N, 4)*1.8 - 2.7, div(N, 4)*1.6 - 1.6, 1>, 0.45
    pigment { rgb 0.02 } finish { ambient 0 diffuse 0.3 specular 4 roughness 0.0004 } }
  #declare N = N + 1;
#end
