#version 330
// The 2016 Nau3D port drew the Earth with a plain lit, textured shader: no atmospheric effect
// (the seed's Figure 7 difference).
uniform mat4 PVM;
uniform mat3 NormalMatrix;
uniform mat4 V;
uniform vec3 lightDirection;  // world space, the way the light travels
in vec4 position;
in vec3 normal;
in vec2 texCoord0;
out vec3 eyeNormal;
out vec3 eyeToLight;
out vec2 uv;
void main() {
    eyeNormal = NormalMatrix * normal;
    eyeToLight = -(V * vec4(lightDirection, 0.0)).xyz;
    uv = texCoord0;
    gl_Position = PVM * position;
}
