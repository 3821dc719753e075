#version 330
in vec4 position;
in vec2 texCoord0;
out vec2 uv;
void main() {
    uv = texCoord0;
    gl_Position = vec4(position.xy, 0.0, 1.0);
}
