// flipaa corpus: sub-pixel geometry.  A lattice of dots about 0.3-0.8 px
// across at 160x120: sparse primary samples hit or miss them by chance.
#version 3.7;
global_settings { assumed_gamma 1.0 }

camera { orthographic location <0, 0, -10> look_at <0, 0, 0> right x*8*image_width/image_height up y*8 }
background { rgb <0.05, 0.05, 0.08> }
light_source { <0, 0, -20> rgb 1 }

#declare J = 0;
#while (J < 14)
  #declare I = 0;
  #while (I < 20)
    sphere { <-5 + I*0.53 + 0.013*J, -3.6 + J*0.55 + 0.017*I, 0>, 0.008 + 0.0012*(I + J)
      pigment { rgb <0.9, 0.95, 1> } finish { ambient 0 diffuse 0 emission 1 } }
    #declare I = I + 1;
  #end
  #declare J = J + 1;
#end
