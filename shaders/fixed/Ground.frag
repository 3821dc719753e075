#version 330
// The fixed variant's ground: in-scattered light plus the albedo lit through the atmosphere
// (c0 + albedo c1), tone-mapped like the sky, from space and from inside alike.
#include "../common/oneil.glsl"
#include "../unity/unity.glsl"
#include "oneil_fixed.glsl"
uniform sampler2D groundTexture;
in vec3 v3Pos;
in vec2 uv;
out vec4 colorOut;
void main() {
    Scatter s = fixedScatter(v3CameraPos, v3Pos, true);
    colorOut = vec4(unityToneMap(s.c0 + texture(groundTexture, uv).rgb * s.c1), 1.0);
}
