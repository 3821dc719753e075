#version 330
// __nauDefault's lighting, as Nau3D's own default material computes it (nauSettings'
// dirLightDifAmbPix): a fixed ambient of 0.3 (not the material's AMBIENT). Untextured:
// Kd * light * N.L + 0.3 Kd + emission, alpha Kd.a. Textured: texels of alpha <= 0.25 are
// discarded, the rest (Kd * light * N.L + emission + 0.3) * texel, alpha texel.a * Kd.a.
uniform vec4 lightColor;
uniform vec4 diffuse;
uniform vec4 emission;
uniform int texCount;
uniform sampler2D texUnit;

in vec3 eyeNormal;
in vec3 eyeToLight;
in vec2 uv;

out vec4 colorOut;

const float AMBIENT = 0.3;

void main() {
    float lambert = max(dot(normalize(eyeNormal), normalize(eyeToLight)), 0.0);
    vec3 lit = diffuse.rgb * lightColor.rgb * lambert;
    if (texCount == 0) {
        colorOut = vec4(lit + AMBIENT * diffuse.rgb + emission.rgb, diffuse.a);
        return;
    }
    vec4 texel = texture(texUnit, uv);
    if (texel.a <= 0.25)
        discard;
    colorOut = vec4((lit + emission.rgb + AMBIENT) * texel.rgb, texel.a * diffuse.a);
}
