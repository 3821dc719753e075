#version 330
// Shows a render target as it is: for ports whose shaders already tone-map (the Unity port).
uniform sampler2D image;
in vec2 uv;
out vec4 colorOut;
void main() {
    colorOut = vec4(texture(image, uv).rgb, 1.0);
}
