// flipaa corpus: a hard shadow edge.  One point light, a slanted slab
// whose sharp shadow crosses an otherwise flat, uniformly lit floor.
// Aliasing source: shadow boundaries only (the slab itself is out of view).
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { location <0, 6, -0.5> look_at <0, 0, 1.5> right x*image_width/image_height angle 50 }
light_source { <-6, 12, 12> rgb 1.2 }
background { rgb 0 }

plane { y, 0 pigment { rgb 0.8 } finish { ambient 0.05 diffuse 0.9 } }
// caster, above and behind the camera's view cone
box { <-0.05, 0, -1>, <0.05, 3.0, 1> rotate y*27 rotate z*-8 translate <-1, 2.2, 6>
      pigment { rgb 0.5 } no_image }
sphere { <1.6, 2.5, 5>, 0.45 pigment { rgb 0.5 } no_image }
