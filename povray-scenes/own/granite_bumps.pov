// flipaa corpus: high-variation texture.  Granite colour noise and bump
// normals vary from pixel to pixel everywhere; there are no edges to find.
// This is the paper's false-positive case: an edge detector refines it all.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 3, -4> look_at <0, 0, 1> right x*image_width/image_height angle 55 }
light_source { <-6, 8, -4> rgb 1.1 }
background { rgb <0.5, 0.6, 0.8> }

plane { y, 0
  pigment { granite color_map { [0 rgb 0.15] [0.4 rgb <0.5, 0.45, 0.4>] [1 rgb 0.9] } scale 0.6 }
  normal { bumps 0.8 scale 0.05 }
  finish { ambient 0 diffuse 0.8 specular 0.3 roughness 0.02 } }
