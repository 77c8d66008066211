// flipaa corpus: refraction.  A glass sphere over a fine stripe pattern;
// the lens magnifies and minifies the stripes, edges move with the IOR.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 8 }

camera { location <0, 5, -3> look_at <0, 0, 0> right x*image_width/image_height angle 45 }
light_source { <4, 10, -6> rgb 1 }
background { rgb 0.2 }

plane { y, 0 pigment { gradient x color_map { [0.5 rgb <0.95, 0.9, 0.2>] [0.5 rgb <0.05, 0.1, 0.4>] } scale 0.3 rotate y*20 }
        finish { ambient 0.05 diffuse 0.9 } }
sphere { <0, 1, 0>, 1
  pigment { rgbf <0.98, 1, 0.98, 0.95> }
  finish { ambient 0 diffuse 0 specular 0.8 roughness 0.001 reflection { 0.04, 1 fresnel on } conserve_energy }
  interior { ior 1.5 } }
