#version 330
// GPU Gems 2 demo (O'Neil's Cg path), SpaceFromAtmosphere, per vertex; Common.cg hard-codes the scale depth 0.25.
#define ONEIL_SCALE_DEPTH 0.25
#include "../common/oneil.glsl"
#define ONEIL_SPACE spaceFromAtmosphere
#include "../common/ground_vertex.glsl"
