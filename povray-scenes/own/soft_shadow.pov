// flipaa corpus: a soft shadow from an area light.  Penumbrae are smooth
// but the 6x6 light grid (no jitter, deterministic) leaves faint bands.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 4, -5> look_at <0, 0.5, 0> right x*image_width/image_height angle 45 }
light_source { <-3, 7, -2> rgb 1
  area_light <2, 0, 0>, <0, 0, 2>, 6, 6 adaptive 1 circular orient }
background { rgb <0.1, 0.1, 0.15> }

plane { y, 0 pigment { rgb 0.85 } finish { ambient 0.03 diffuse 0.9 } }
cylinder { <0, 0, 0>, <0, 1.6, 0>, 0.5 translate <0.3, 0, 0.8> pigment { rgb <0.8, 0.3, 0.2> } }
box { <-0.4, 0, -0.4>, <0.4, 0.5, 0.4> rotate y*35 translate <-1.3, 0, -0.4> pigment { rgb <0.2, 0.5, 0.8> } }
