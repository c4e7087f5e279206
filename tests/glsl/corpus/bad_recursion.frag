#version 100
// GLSL ES 1.00 §6.1: no recursion (glslang finds it only when linking).
precision mediump float;
varying float v_x;

float halve(float x) // expect: recursion
{
    return x < 1.0 ? x : halve(x * 0.5);
}

void main()
{
    gl_FragColor = vec4(halve(v_x));
}
