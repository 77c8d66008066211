// flipaa corpus: perspective checker to the horizon.  Square cells shrink
// below one pixel towards the horizon and beat with the pixel grid (moire).
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 1.2, -4> look_at <0, 0.9, 10>
         right x*image_width/image_height angle 60 }
light_source { <20, 40, -30> rgb 1 }
sky_sphere { pigment { gradient y color_map { [0 rgb <0.6, 0.7, 0.9>] [1 rgb <0.2, 0.3, 0.7>] } } }

plane { y, 0
  pigment { checker rgb 0.95 rgb 0.03 scale 0.5 rotate y*12 }
  finish { ambient 0 diffuse 1 } }
