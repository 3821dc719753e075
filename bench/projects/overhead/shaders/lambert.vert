#version 330
// Lambert, per vertex normal in eye space; the light direction is world space (where it travels).
uniform mat4 PVM;
uniform mat3 NormalMatrix;
uniform mat4 V;
uniform vec4 lightDirection;

in vec4 position;
in vec3 normal;

out vec3 eyeNormal;
out vec3 eyeToLight;

void main() {
    eyeNormal = NormalMatrix * normal;
    eyeToLight = -(V * vec4(lightDirection.xyz, 0.0)).xyz;
    gl_Position = PVM * position;
}
