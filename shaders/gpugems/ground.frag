#version 330
// GPU Gems 2 demo, Ground*: in-scatter plus albedo times transmittance (Cg: c0 + texture * c1)
uniform sampler2D groundTexture;
in vec3 c0;
in vec3 c1;
in vec2 uv;
out vec4 colorOut;
void main() {
    colorOut = vec4(c0 + texture(groundTexture, uv).rgb * c1, 1.0);
}
