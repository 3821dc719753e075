// Shared pieces of the per-pixel single-scattering shaders.
const float PI = 3.14159265358979;

// Distances along a ray (origin o, unit direction d) to a sphere of radius r at the origin;
// returns (near, far), or far < near when the ray misses.
vec2 raySphere(vec3 o, vec3 d, float r) {
    float b = dot(o, d);
    float c = dot(o, o) - r * r;
    float disc = b * b - c;
    if (disc < 0.0)
        return vec2(1.0, -1.0);
    float s = sqrt(disc);
    return vec2(-b - s, -b + s);
}

float rayleighPhase(float cosTheta) {
    return 0.75 * (1.0 + cosTheta * cosTheta);
}

// Cornette-Shanks, g > 0 scatters forward (cosTheta = angle between the view ray and the sun).
float miePhase(float cosTheta, float g) {
    float g2 = g * g;
    return 1.5 * ((1.0 - g2) / (2.0 + g2)) * (1.0 + cosTheta * cosTheta)
           / pow(max(1.0 + g2 - 2.0 * g * cosTheta, 1e-6), 1.5);
}
