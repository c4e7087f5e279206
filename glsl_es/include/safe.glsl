// Numerically guarded helpers shared by the object shaders (GLSL ES 1.00).
// Included after the fragment shader's precision statement.

// Largest component below which a vector counts as zero. 1e-3 is well inside
// mediump's normal range (2^-14), so the guard itself never underflows.
const float SAFE_EPS = 1.0e-3;

// normalize(v), or `fallback` when v has (almost) zero length: no inversesqrt(0).
// v is first divided by its largest component, so dot() lies in [1, 3] and cannot
// overflow fp16 mediump (65504) however long v is.
vec3 safe_normalize(vec3 v, vec3 fallback)
{
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (m < SAFE_EPS) {
        return fallback;
    }
    vec3 u = v / m;
    return u * inversesqrt(dot(u, u));
}

// Schlick's Fresnel approximation, F = F0 + (1 - F0) (1 - cos(theta))^5.
float fresnel_schlick(float cos_theta, float f0)
{
    float m = clamp(1.0 - cos_theta, 0.0, 1.0);
    float m2 = m * m;
    return f0 + (1.0 - f0) * m2 * m2 * m;
}
