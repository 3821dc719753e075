#version 330
// The Unity port's SkyFromSpace with the same math evaluated per pixel instead of per vertex
// (vertex shader: common/world.vert). The sample count is the nSamples uniform.
#define ONEIL_SCALE_DEPTH 0.25
#include "../common/oneil.glsl"
#include "../unity/unity.glsl"

in vec3 v3Pos;
in vec2 uv;
out vec4 colorOut;
void main() {
    Scatter s = skyFromSpace(v3CameraPos, v3Pos);
    colorOut = unitySky(s.c0, s.c1, v3CameraPos - v3Pos, true);
}
