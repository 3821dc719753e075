#version 330
// Depth only: lays down the planet's depth so a later draw in the same pass is hidden behind it.
uniform mat4 PVM;
in vec4 position;
void main() {
    gl_Position = PVM * position;
}
