#version 330
// Unity port, SkyFromAtmosphere: Rayleigh and Mie phases, tone map, opaque
#include "../common/oneil.glsl"
#include "unity.glsl"
in vec3 c0;
in vec3 c1;
in vec3 v3Direction;
out vec4 colorOut;
void main() {
    colorOut = unitySky(c0, c1, v3Direction, false);
}
