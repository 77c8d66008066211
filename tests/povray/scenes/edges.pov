// edges.pov - a small, fast scene for the flipaa POV-Ray tests: geometric
// edges at many angles, a hard shadow, a checker that aliases towards the
// horizon, a transparent object and sky in the same frame.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera {
	location <0, 1.6, -5>
	look_at <0, 0.6, 0>
	angle 50
}

light_source { <-4, 6, -3> color rgb 1 }

sky_sphere { pigment { gradient y color_map { [0 color rgb <0.6, 0.7, 1>] [1 color rgb <0.1, 0.2, 0.6>] } } }

plane {
	y, 0
	pigment { checker color rgb 0.9 color rgb 0.1 scale 0.5 }
}

sphere {
	<-1.2, 0.8, 0>, 0.8
	pigment { color rgb <1, 0.3, 0.2> }
	finish { specular 0.6 roughness 0.02 }
}

box {
	<-0.5, 0, -0.5>, <0.5, 1, 0.5>
	rotate y * 33
	translate <1.1, 0, 0.4>
	pigment { color rgb <0.2, 0.8, 0.3> }
}

cylinder {
	<0, 0.05, -1.5>, <0.3, 1.8, 1.5>, 0.06
	pigment { color rgbf <0.9, 0.9, 1, 0.7> }
}
