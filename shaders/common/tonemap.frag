#version 330
// Exposure tone mapping, 1 - exp(-exposure * L), as in O'Neil's and the Unity port's shaders.
uniform sampler2D hdr;
uniform float fExposure;
in vec2 uv;
out vec4 colorOut;
void main() {
    vec3 c = texture(hdr, uv).rgb;
    colorOut = vec4(1.0 - exp(-fExposure * c), 1.0);
}
