#version 330
// Unity port, GroundFromSpace fragment: col = tonemap(c0 + 0.25 c1); out = texel * col.b + col
#include "../common/oneil.glsl"
#include "unity.glsl"
uniform sampler2D groundTexture;
in vec3 c0;
in vec3 c1;
in vec2 uv;
out vec4 colorOut;
void main() {
    colorOut = unityGroundFromSpace(c0, c1, texture(groundTexture, uv).rgb);
}
