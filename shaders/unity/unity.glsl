// What Scrawk's Unity port does after the O'Neil math, in its fragment shaders.
uniform float fExposure;  // Unity's m_hdrExposure (0.8 by default): tone mapping inside each shader

vec3 unityToneMap(vec3 colour) { return 1.0 - exp(-colour * fExposure); }

// both phase functions (the Cg behaviour), then the tone map; SkyFromSpace puts blue in alpha, which
// Unity blends with (SrcAlpha, OneMinusSrcAlpha): the compose pass does that blend here
vec4 unitySky(vec3 c0, vec3 c1, vec3 v3Direction, bool alphaFromBlue) {
    float fCos = dot(oneilLightPos(), v3Direction) / length(v3Direction);
    float fCos2 = fCos * fCos;
    vec3 colour = unityToneMap(rayleighPhase(fCos2) * c0 + miePhase(fCos, fCos2, g, g * g) * c1);
    return vec4(colour, alphaFromBlue ? colour.b : 1.0);
}

// GroundFromSpace as Unity writes it: not c0 + albedo * c1, but texel * tonemapped.b + tonemapped
vec4 unityGroundFromSpace(vec3 c0, vec3 c1, vec3 texel) {
    vec3 colour = unityToneMap(c0 + 0.25 * c1);
    return vec4(texel * colour.b + colour, 1.0);
}

// GroundFromAtmosphere as Unity writes it: a fixed green albedo and no tone map
vec4 unityGroundFromAtmosphere(vec3 c0, vec3 c1) {
    return vec4(c0 + vec3(0.1, 0.4, 0.1) * c1, 1.0);
}
