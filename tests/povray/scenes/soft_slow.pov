// soft_slow.pov - edges and a soft shadow from a 12x12 area light: slow
// enough per pixel that each pass of +AM4 lasts about a second or more at
// 320x240 (measured: presample 1.2 s, whole trace 4.0 s on 2 threads of a
// loaded 2-core machine), for the tests that interrupt a render mid-pass.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera {
	location <0, 1.6, -5>
	look_at <0, 0.6, 0>
	angle 50
}

light_source {
	<-4, 6, -3> color rgb 1
	area_light 2 * x, 2 * z, 12, 12
}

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
