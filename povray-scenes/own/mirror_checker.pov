// flipaa corpus: a mirror reflecting a checker.  The edges live only in
// the reflection: a curved mirror compresses the checker to sub-pixel size.
#version 3.7;
global_settings { assumed_gamma 1.0 max_trace_level 5 }

camera { location <0, 2.2, -5> look_at <0, 0.8, 0> right x*image_width/image_height angle 48 }
light_source { <5, 10, -8> rgb 1 }
background { rgb <0.3, 0.35, 0.4> }

plane { y, 0 pigment { checker rgb <0.9, 0.85, 0.7> rgb <0.1, 0.12, 0.3> scale 0.4 }
        finish { ambient 0 diffuse 0.9 } }
sphere { <0, 1.1, 0>, 1.1
  pigment { rgb 0 } finish { ambient 0 diffuse 0 reflection { 0.92 } specular 0.6 roughness 0.002 } }
box { <-3, 0, 3>, <3, 2.5, 3.1> pigment { checker rgb 0.9 rgb 0.05 scale 0.25 } finish { ambient 0 diffuse 0.9 } }
