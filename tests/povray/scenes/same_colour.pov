// same_colour.pov - two boxes of one flat grey in front of a background of
// the same grey: every ray gets rgb 0.5, so colours see no edge, while the
// primary rays hit three things (two boxes and nothing).  With
// Antialias_Object_Edges the pixels on their borders are refined, without
// it none is (tests/povray/am4-signals.sh).
#version 3.7;
global_settings { assumed_gamma 1.0 ambient_light 1 }

camera {
	orthographic
	location <0, 0, -10>
	look_at <0, 0, 0>
	right x * 4 / 3
	up y
}

background { color rgb 0.5 }

#declare Flat = texture { pigment { color rgb 0.5 } finish { ambient 1 diffuse 0 } }

box { <-0.5, -0.3, 0>, <0.013, 0.3, 1> texture { Flat } }
box { <0.013, -0.3, 0>, <0.4, 0.3, 1> rotate z * 7 texture { Flat } }
