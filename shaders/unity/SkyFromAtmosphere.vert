#version 330
// Unity port, SkyFromAtmosphere, per vertex; scale() hard-codes 0.25.
#define ONEIL_SCALE_DEPTH 0.25
#include "../common/oneil.glsl"
#define ONEIL_SKY skyFromAtmosphere
#include "../common/sky_vertex.glsl"
