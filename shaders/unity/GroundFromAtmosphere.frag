#version 330
// Unity port, GroundFromAtmosphere fragment: c0 + (0.1, 0.4, 0.1) c1, no tone map
#include "../common/oneil.glsl"
#include "unity.glsl"
in vec3 c0;
in vec3 c1;
in vec2 uv;
out vec4 colorOut;
void main() {
    colorOut = unityGroundFromAtmosphere(c0, c1);
}
