// flipaa corpus: a flat scene.  One constant colour fills the frame; any
// refinement here is pure waste and the error of every method must be 0.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 0, -5> look_at <0, 0, 0> right x*image_width/image_height }
background { rgb <0.4, 0.5, 0.3> }
