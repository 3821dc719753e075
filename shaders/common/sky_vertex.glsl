// Per-vertex sky: the vertex shader every port's Sky* shader shares. Before including, define
// ONEIL_SKY as skyFromSpace or skyFromAtmosphere (and include oneil.glsl).
uniform mat4 PVM;
uniform mat4 M;
in vec4 position;
out vec3 c0;
out vec3 c1;
out vec3 v3Direction;  // vertex -> camera, as in the original

void main() {
    vec3 v3Pos = (M * position).xyz;
    Scatter s = ONEIL_SKY(v3CameraPos, v3Pos);
    c0 = s.c0;
    c1 = s.c1;
    v3Direction = v3CameraPos - v3Pos;
    gl_Position = PVM * position;
}
