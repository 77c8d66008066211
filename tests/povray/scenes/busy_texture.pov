// busy_texture.pov - a plane filling the view with a checker finer than a
// pixel, lit by one light; with Declare=Shadow=1 the hard shadow of a
// sphere the camera does not see (no_image) lies across it.  The texture
// varies in every pixel, the light only at the shadow's edge: the
// texture-aware gradient (Antialias_Texture_Gradient) refines (nearly)
// nothing without the shadow and the shadow's edge with it
// (tests/povray/am4-signals.sh).
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera {
	location <0, 4, -4>
	look_at <0, 0, 0>
	angle 40
}

light_source { <-3, 8, -2> color rgb 1 }

plane {
	y, 0
	pigment { checker color rgb 0.9 color rgb 0.25 scale 0.013 }
	finish { ambient 0.1 diffuse 0.9 }
}

#ifndef (Shadow) #declare Shadow = 0; #end
#if (Shadow)
sphere {
	<0.3, 0.8, 0.5>, 0.6
	pigment { color rgb <0.8, 0.3, 0.2> }
	no_image
}
#end
