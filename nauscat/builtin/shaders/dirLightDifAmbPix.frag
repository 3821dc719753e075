#version 330
uniform vec4 lightColor;
uniform vec4 diffuse;
uniform vec4 ambient;
uniform vec4 emission;
uniform int texCount;
uniform sampler2D texUnit;

in vec3 eyeNormal;
in vec3 eyeToLight;
in vec2 uv;

out vec4 colorOut;

void main() {
    vec4 base = diffuse;
    if (texCount > 0)
        base *= texture(texUnit, uv);
    float lambert = max(dot(normalize(eyeNormal), normalize(eyeToLight)), 0.0);
    vec3 rgb = base.rgb * (lightColor.rgb * lambert + ambient.rgb) + emission.rgb;
    colorOut = vec4(rgb, base.a);
}
