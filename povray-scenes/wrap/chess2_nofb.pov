// flipaa corpus wrapper: Debian's example scene advanced/chess2.pov, used in
// place (found through +L), with its focal blur switched off.  The example
// hard-codes its focal-blur quality, so a +D declare cannot reach it; POV-Ray
// uses the last camera of a scene, so this file adds a plain pinhole camera
// with the example's viewpoint (location, direction, look_at) after it.
#include "chess2.pov"
camera { location <59, 20, -55> direction <0, 0, 2> up <0, 1, 0>
         right x*image_width/image_height look_at <0, -1, 1> }
