#version 330
uniform vec4 diffuse;

in vec3 eyeNormal;
in vec3 eyeToLight;

out vec4 colorOut;

void main() {
    float lambert = max(dot(normalize(eyeNormal), normalize(eyeToLight)), 0.0);
    colorOut = vec4(diffuse.rgb * (0.15 + 0.85 * lambert), diffuse.a);
}
