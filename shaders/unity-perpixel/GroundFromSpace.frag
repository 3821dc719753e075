#version 330
// The Unity port's GroundFromSpace with the same math evaluated per pixel instead of per vertex
// (vertex shader: common/world.vert). The sample count is the nSamples uniform.

#include "../common/oneil.glsl"
#include "../unity/unity.glsl"
uniform sampler2D groundTexture;
in vec3 v3Pos;
in vec2 uv;
out vec4 colorOut;
void main() {
    Scatter s = groundFromSpace(v3CameraPos, v3Pos);
    colorOut = unityGroundFromSpace(s.c0, s.c1, texture(groundTexture, uv).rgb);
}
