#version 330
// Single scattering (Rayleigh + Mie) ray-marched per pixel, in O'Neil's units: the atmosphere's
// thickness is 1 after scaling by fScale, densities fall as exp(-height / fScaleDepth).
#include "common.glsl"

uniform mat4 invProjection;
uniform mat4 invView;
uniform vec4 cameraPos;
uniform vec4 lightDirection;   // the direction sunlight travels (Nau3D's DIRECTION)
uniform float fInnerRadius;
uniform float fOuterRadius;
uniform float fScaleDepth;
uniform float fKr;
uniform float fKm;
uniform float fESun;
uniform float g;
uniform vec3 v3Wavelength;     // micrometres
uniform int nSamples;
uniform vec3 groundAlbedo;

in vec2 uv;
out vec4 radiance;

float fScale;

float density(vec3 p) {
    return exp(-(length(p) - fInnerRadius) * fScale / fScaleDepth);
}

// optical depth (scaled units) from p towards the sun, or -1 when the planet blocks it
float sunDepth(vec3 p, vec3 toSun) {
    if (raySphere(p, toSun, fInnerRadius * 0.9999).x > 0.0)
        return -1.0;
    float far = raySphere(p, toSun, fOuterRadius).y;
    float step = far / float(nSamples);
    float depth = 0.0;
    for (int i = 0; i < nSamples; ++i)
        depth += density(p + toSun * (float(i) + 0.5) * step);
    return depth * step * fScale;
}

void main() {
    fScale = 1.0 / (fOuterRadius - fInnerRadius);
    vec4 clip = vec4(uv * 2.0 - 1.0, 1.0, 1.0);
    vec4 eye = invProjection * clip;
    vec3 dir = normalize((invView * vec4(eye.xyz / eye.w, 0.0)).xyz);
    vec3 origin = cameraPos.xyz;
    vec3 toSun = -normalize(lightDirection.xyz);
    vec3 invWl4 = 1.0 / pow(v3Wavelength, vec3(4.0));
    vec3 extinction = 4.0 * PI * (fKr * invWl4 + fKm);

    vec2 atm = raySphere(origin, dir, fOuterRadius);
    if (atm.y < 0.0 || atm.y < atm.x) {
        radiance = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    float start = max(atm.x, 0.0);
    float end = atm.y;
    vec2 ground = raySphere(origin, dir, fInnerRadius);
    bool hitsGround = ground.y >= ground.x && ground.x > 0.0;
    if (hitsGround)
        end = ground.x;

    float step = (end - start) / float(nSamples);
    float viewDepth = 0.0;
    vec3 sumR = vec3(0.0);
    vec3 sumM = vec3(0.0);
    for (int i = 0; i < nSamples; ++i) {
        vec3 p = origin + dir * (start + (float(i) + 0.5) * step);
        float d = density(p) * step * fScale;
        viewDepth += 0.5 * d;
        float toSunDepth = sunDepth(p, toSun);
        if (toSunDepth >= 0.0) {
            vec3 attenuation = exp(-extinction * (viewDepth + toSunDepth));
            sumR += d * attenuation * invWl4;
            sumM += d * attenuation;
        }
        viewDepth += 0.5 * d;
    }
    float cosTheta = dot(dir, toSun);
    // O'Neil's normalisation: phase functions without 1/(4 pi), constants K * ESun
    vec3 colour = fESun * (fKr * rayleighPhase(cosTheta) * sumR + fKm * miePhase(cosTheta, g) * sumM);
    if (hitsGround) {
        vec3 p = origin + dir * end;
        vec3 n = normalize(p);
        float sd = sunDepth(p, toSun);
        float lit = max(dot(n, toSun), 0.0);
        vec3 sunAtGround = sd >= 0.0 ? fESun * exp(-extinction * sd) : vec3(0.0);
        colour += groundAlbedo / PI * sunAtGround * lit * exp(-extinction * viewDepth);
    }
    radiance = vec4(colour, 1.0);
}
