#version 330
// Unity port (Scrawk/GPU-GEMS-Atmospheric-Scatter), SkyFromSpace, per vertex; scale() hard-codes 0.25.
#define ONEIL_SCALE_DEPTH 0.25
#include "../common/oneil.glsl"
#define ONEIL_SKY skyFromSpace
#include "../common/sky_vertex.glsl"
