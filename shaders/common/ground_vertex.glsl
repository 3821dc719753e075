// Per-vertex ground (and space objects): define ONEIL_GROUND as groundFromSpace or
// groundFromAtmosphere — or ONEIL_SPACE as spaceFromSpace or spaceFromAtmosphere — then include.
uniform mat4 PVM;
uniform mat4 M;
in vec4 position;
in vec2 texCoord0;
out vec3 c0;
out vec3 c1;
out vec2 uv;

void main() {
    vec3 v3Pos = (M * position).xyz;
#ifdef ONEIL_SPACE
    c0 = vec3(0.0);
    c1 = ONEIL_SPACE(v3CameraPos, v3Pos);
#else
    Scatter s = ONEIL_GROUND(v3CameraPos, v3Pos);
    c0 = s.c0;
    c1 = s.c1;
#endif
    uv = texCoord0;
    gl_Position = PVM * position;
}
