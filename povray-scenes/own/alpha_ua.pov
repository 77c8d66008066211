// flipaa corpus: transparency meant for +UA (alpha output).  No background:
// silhouettes against alpha 0, a semi-transparent filtered pane, thin
// edges where the alpha channel itself must be anti-aliased.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 1, -5> look_at <0, 0.5, 0> right x*image_width/image_height angle 45 }
light_source { <3, 6, -6> rgb 1 }

torus { 0.9, 0.06 rotate x*70 rotate y*20 translate <-1, 0.8, 0> pigment { rgb <0.9, 0.4, 0.1> } }
sphere { <1.1, 0.5, 0.4>, 0.7 pigment { rgbt <0.3, 0.7, 0.9, 0.6> } }
box { <-0.6, -0.6, -0.02>, <0.6, 0.6, 0.02> rotate z*30 translate <0, 0.2, -0.8>
      pigment { rgbf <0.9, 0.2, 0.4, 0.7> } }
#declare N = 0;
#while (N < 8)
  cylinder { <-2.2, -0.7 + 0.05*N, 0>, <2.2, -0.4 + 0.09*N, 0>, 0.01 pigment { rgb 0.9 } }
  #declare N = N + 1;
#end
