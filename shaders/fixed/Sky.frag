#version 330
// The fixed variant's sky, from space and from inside the atmosphere alike: both phase functions,
// the tone map 1 - exp(-exposure colour) as the Unity port, opaque (alpha 1).
#include "../common/oneil.glsl"
#include "../unity/unity.glsl"
#include "oneil_fixed.glsl"
in vec3 v3Pos;
in vec2 uv;
out vec4 colorOut;
void main() {
    Scatter s = fixedScatter(v3CameraPos, v3Pos, false);
    colorOut = vec4(unitySky(s.c0, s.c1, v3CameraPos - v3Pos, false).rgb, 1.0);
}
