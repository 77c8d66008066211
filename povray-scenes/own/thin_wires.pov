// flipaa corpus: thin geometry.  A fan of wires much thinner than a pixel
// at 160x120, spread over 0..180 degrees, in front of a plain backdrop.
// Aliasing source: geometric edges and sub-pixel features (broken lines).
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { orthographic location <0, 0, -10> look_at <0, 0, 0>
         right x*8*image_width/image_height up y*8 }
background { rgb <0.9, 0.9, 0.85> }
light_source { <-5, 10, -20> rgb 1 }

#declare Wire = cylinder { <-3.6, 0, 0>, <3.6, 0, 0>, 0.006 }
#declare N = 0;
#while (N < 23)
  object { Wire
    rotate z*(N*180/23 + 1.7)
    translate <0.01*N, 0.005*N, 0>
    pigment { rgb <0.05, 0.05, 0.1> }
    finish { ambient 0 diffuse 0.6 emission 0.1 } }
  #declare N = N + 1;
#end
// a few near-axis grid lines: slopes that alias worst
#declare K = -5;
#while (K <= 5)
  object { Wire scale <1, 2, 1> rotate z*(0.6*K) translate <0, 0.55*K, 0.2>
    pigment { rgb <0.5, 0.1, 0.05> } finish { ambient 0 emission 0.5 } }
  #declare K = K + 1;
#end
