#version 100
// Section 6.1.1: "Structure declarations are not permitted as part of parameter declarations
// or return type declarations."
precision mediump float;
varying vec2 v_uv;

float sum(struct Pair { float a; float b; } p) // expect: struct_in_signature
{
    return p.a + p.b;
}

void main()
{
    gl_FragColor = vec4(v_uv, 0.0, 1.0);
}
