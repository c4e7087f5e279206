// Shared helper for the corpus (GLSL ES 1.00, no #version: it is included).
float half_lambert(vec3 n, vec3 l)
{
    return dot(normalize(n), l) * 0.5 + 0.5;
}
