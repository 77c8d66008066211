// flipaa corpus: slow ramps near the threshold.  Smooth gradients whose
// neighbouring pixels differ by about the AA threshold, plus faint steps of
// 1-3 % contrast: a detector either refines everything or misses the steps.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { orthographic location <0, 0, -10> look_at <0, 0, 0> right x*4*image_width/image_height up y*4 }
background { rgb 0 }

// top half: a gentle ramp across the width
box { <-4, 0, 0>, <4, 2, 1>
  pigment { gradient x color_map { [0 rgb 0.1] [1 rgb 0.9] } scale 8 translate -4*x }
  finish { ambient 0 diffuse 0 emission 1 } }
// bottom half: faint slanted steps on a mid-grey
box { <-4, -2, 0>, <4, 0, 1>
  pigment { gradient x color_map { [0 rgb 0.45] [0.25 rgb 0.45] [0.25 rgb 0.46] [0.5 rgb 0.46]
                                   [0.5 rgb 0.48] [0.75 rgb 0.48] [0.75 rgb 0.51] [1 rgb 0.51] }
            scale 2 rotate z*-7 }
  finish { ambient 0 diffuse 0 emission 1 } }
