#version 100
// good-for: glslang
// Section 5.10: a constant expression may be "an expression formed by an operator on operands
// that are constant expressions"; the sequence operator (section 5.9) is one of them in 1.00.
precision mediump float;
const float k = (0.25, 0.5);
const int n = 2;
float weights[(n, 3)];

void main()
{
    weights[0] = k;
    weights[1] = k;
    weights[2] = k;
    gl_FragColor = vec4(weights[0] + weights[1] + weights[2]);
}
