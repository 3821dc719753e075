#version 330
// GPU Gems 2 demo, Space*: the object's texture times the atmosphere's transmittance
uniform sampler2D spaceTexture;
in vec3 c0;
in vec3 c1;
in vec2 uv;
out vec4 colorOut;
void main() {
    colorOut = vec4(texture(spaceTexture, uv).rgb * c1, 1.0);
}
