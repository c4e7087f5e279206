#version 100
// good-for: struct_in_signature parameter_hidden
// Section 4.2.2: "A function body has a scope nested inside the function's definition", so a
// body declaration may hide a parameter (dEQP scoping.valid.local_variable_hides_function_
// parameter). Structures used in signatures are declared at global scope (section 6.1.1).
precision mediump float;
varying vec2 v_uv;
struct Pair { float a; float b; };

float pick(float x, Pair p)
{
    float x = p.a + p.b;
    return x;
}

void main()
{
    gl_FragColor = vec4(pick(v_uv.x, Pair(v_uv.x, v_uv.y)));
}
