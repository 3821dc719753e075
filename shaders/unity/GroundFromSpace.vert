#version 330
// Unity port, GroundFromSpace, per vertex; scale() uses fScaleDepth.
#include "../common/oneil.glsl"
#define ONEIL_GROUND groundFromSpace
#include "../common/ground_vertex.glsl"
