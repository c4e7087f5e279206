// Numerically guarded helpers shared by the object shaders (GLSL ES 1.00).
// Included after the fragment shader's precision statement.

// Squared length below which a vector counts as zero. 1e-4 is well inside
// mediump's normal range (2^-14), so the guard itself never underflows.
const float SAFE_EPS2 = 1.0e-4;

// normalize(v), or `fallback` when v has (almost) zero length: no inversesqrt(0).
vec3 safe_normalize(vec3 v, vec3 fallback)
{
    float len2 = dot(v, v);
    if (len2 < SAFE_EPS2) {
        return fallback;
    }
    return v * inversesqrt(len2);
}

// Schlick's Fresnel approximation, F = F0 + (1 - F0) (1 - cos(theta))^5.
float fresnel_schlick(float cos_theta, float f0)
{
    float m = clamp(1.0 - cos_theta, 0.0, 1.0);
    float m2 = m * m;
    return f0 + (1.0 - f0) * m2 * m2 * m;
}
