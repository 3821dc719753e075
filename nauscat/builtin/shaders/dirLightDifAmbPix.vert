#version 330
// __nauDefault: per-pixel directional diffuse + ambient, lit by the pass's first light.
uniform mat4 PVM;
uniform mat4 V;
uniform mat3 NormalMatrix;
uniform vec4 lightDirection;  // world space, the direction the light travels

in vec4 position;
in vec3 normal;
in vec2 texCoord0;

out vec3 eyeNormal;
out vec3 eyeToLight;
out vec2 uv;

void main() {
    eyeNormal = normalize(NormalMatrix * normal);
    eyeToLight = -(V * vec4(lightDirection.xyz, 0.0)).xyz;
    uv = texCoord0;
    gl_Position = PVM * position;
}
