#version 330
// Unity port, GroundFromAtmosphere, per vertex; scale() hard-codes 0.25.
#define ONEIL_SCALE_DEPTH 0.25
#include "../common/oneil.glsl"
#define ONEIL_GROUND groundFromAtmosphere
#include "../common/ground_vertex.glsl"
