// A helper with an undeclared identifier.
float broken(float x)
{
    return x * undeclared_scale; // expect: glslang
}
