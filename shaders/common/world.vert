#version 330
// Per-pixel variants: hand the fragment shader the world-space point; it does the scattering.
uniform mat4 PVM;
uniform mat4 M;
in vec4 position;
in vec2 texCoord0;
out vec3 v3Pos;
out vec2 uv;
void main() {
    v3Pos = (M * position).xyz;
    uv = texCoord0;
    gl_Position = PVM * position;
}
