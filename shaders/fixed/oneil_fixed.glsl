// The fixed variant: O'Neil's structure (nSamples along the view, the same outputs c0 and c1),
// evaluated per pixel, with the failures of the original corrected:
//  - scale() only where it was fitted (thickness 2.5 % of the radius, scale depth 0.25, the ray
//    going up); elsewhere the optical depth toward the sun is integrated numerically, and a sun ray
//    through the planet is a shadow, not an extrapolated polynomial;
//  - every density in scaled units (no camera-depth term that is right only for radius 40);
//  - exp() never sees a huge argument: densities are capped at the ground value, depths bounded;
//  - one function for a camera inside or outside the atmosphere, so the switch at the outer radius
//    is continuous.
// Needs ../common/oneil.glsl included first.

const float FIXED_MAX_DEPTH = 80.0;  // exp(-80) is 0 in float; larger arguments only risk overflow

bool fixedFitHolds() {
    return abs((fOuterRadius - fInnerRadius) / fInnerRadius - 0.025) < 1e-3 && abs(fScaleDepth - 0.25) < 1e-3;
}

float fixedDensity(vec3 p) {
    // capped at the ground's: a camera below the surface must not make exp() explode
    return exp(min(oneilScaleOverScaleDepth() * (fInnerRadius - length(p)), 0.0));
}

// 8-point Gauss-Legendre on [0, 1]
const float GL_X[8] = float[8](0.0198550718, 0.1016667613, 0.2372337950, 0.4082826788,
                               0.5917173212, 0.7627662050, 0.8983332387, 0.9801449282);
const float GL_W[8] = float[8](0.0506142681, 0.1111905172, 0.1568533229, 0.1813418917,
                               0.1813418917, 0.1568533229, 0.1111905172, 0.0506142681);

// optical depth (in atmosphere thicknesses, density 1 at the ground) from p along unit d to the top;
// FIXED_MAX_DEPTH when the planet is in the way
float fixedDepthToSpace(vec3 p, vec3 d) {
    float b = dot(p, d);
    float cInner = dot(p, p) - fInnerRadius * fInnerRadius;
    if (cInner > 0.0 && b < 0.0 && b * b > cInner)
        return FIXED_MAX_DEPTH;  // the ray meets the planet: the point is in its shadow
    float r = length(p);
    if (fixedFitHolds() && b >= 0.0 && r <= fOuterRadius * 1.0001 && r >= fInnerRadius)
        return fixedDensity(p) * scale(b / r);  // O'Neil's fit, where it holds
    float far = -b + sqrt(max(b * b - (dot(p, p) - fOuterRadius * fOuterRadius), 0.0));
    if (far <= 0.0)
        return 0.0;
    // two panels: the density falls fastest near the start
    float split = 0.2 * far;
    float sum = 0.0;
    for (int i = 0; i < 8; ++i) {
        sum += GL_W[i] * split * fixedDensity(p + d * (GL_X[i] * split));
        sum += GL_W[i] * (far - split) * fixedDensity(p + d * (split + GL_X[i] * (far - split)));
    }
    return min(sum * oneilScale(), FIXED_MAX_DEPTH);
}

// the view ray from `cam` through `pos`, in the atmosphere, up to `pos` (the outer sphere for the sky,
// the ground for the ground); c0/c1 as O'Neil's sky (Rayleigh, Mie) or ground (in-scatter,
// transmittance of sunlight to the end point and back)
Scatter fixedScatter(vec3 cam, vec3 pos, bool toGround) {
    vec3 ray = pos - cam;
    float far = length(ray);
    ray /= far;
    float near = 0.0;
    if (length(cam) > fOuterRadius)
        near = max(oneilNearOuter(cam, ray), 0.0);
    vec3 start = cam + ray * near;
    far = max(far - near, 0.0);
    vec3 L = oneilLightPos();
    vec3 ext = oneilExtinction();
    float step = far / float(nSamples);
    float scaledStep = step * oneilScale();
    float viewDepth = 0.0;
    vec3 sum = vec3(0.0);
    for (int i = 0; i < nSamples; i++) {
        vec3 p = start + ray * ((float(i) + 0.5) * step);
        float rho = fixedDensity(p);
        viewDepth += 0.5 * rho * scaledStep;
        float tau = min(viewDepth + fixedDepthToSpace(p, L), FIXED_MAX_DEPTH);
        sum += exp(-tau * ext) * (rho * scaledStep);
        viewDepth += 0.5 * rho * scaledStep;
    }
    Scatter s;
    if (toGround) {
        s.c0 = sum * (oneilInvWavelength() * fKr * fESun + fKm * fESun);
        s.c1 = exp(-min(viewDepth + fixedDepthToSpace(pos, L), FIXED_MAX_DEPTH) * ext);
    } else {
        s.c0 = sum * (oneilInvWavelength() * fKr * fESun);
        s.c1 = sum * (fKm * fESun);
    }
    return s;
}
