// A helper that asks for highp without checking GL_FRAGMENT_PRECISION_HIGH.
float precise_length(vec3 v)
{
    highp float l2 = dot(v, v); // expect: fragment_highp
    return sqrt(l2);
}
