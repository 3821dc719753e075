#version 330
out vec4 colorOut;
void main() {
    colorOut = vec4(0.0);  // masked out by the state's COLOR_MASK_B4
}
