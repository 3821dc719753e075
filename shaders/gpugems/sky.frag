#version 330
// GPU Gems 2 demo, Sky*: phase_R c0 + phase_M c1 into the float target (the Cg shaders; the GLSL
// files of the distribution drop the Rayleigh phase). Alpha = blue. The demo adds it (ONE, ONE) to
// what is behind: here the compose pass does the adding, so the sky pass's output is the sky alone.
#include "../common/oneil.glsl"
in vec3 c0;
in vec3 c1;
in vec3 v3Direction;
out vec4 colorOut;
void main() {
    float fCos = dot(oneilLightPos(), v3Direction) / length(v3Direction);
    float fCos2 = fCos * fCos;
    vec3 colour = rayleighPhase(fCos2) * c0 + miePhase(fCos, fCos2, g, g * g) * c1;
    colorOut = vec4(colour, colour.b);
}
