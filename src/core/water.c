/* Default water properties. */
#include <freeboard/water.h>

fbWaterDef fb_water_def_default(void) {
    fbWaterDef water;
    water.density = 1025.0; /* CFD report, sea water [kg/m^3] */
    water.gravity = 9.81;   /* [m/s^2] */
    return water;
}
