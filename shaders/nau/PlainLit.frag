#version 330
uniform sampler2D groundTexture;
uniform vec4 lightColor;
uniform vec4 ambient;
in vec3 eyeNormal;
in vec3 eyeToLight;
in vec2 uv;
out vec4 colorOut;
void main() {
    vec3 albedo = texture(groundTexture, uv).rgb;
    float lambert = max(dot(normalize(eyeNormal), normalize(eyeToLight)), 0.0);
    colorOut = vec4(albedo * (lightColor.rgb * lambert + ambient.rgb), 1.0);
}
