#version 100
// good-for: unary_operand
// Section 5.9: the arithmetic unary operators work on int and float scalars, vectors and
// matrices; unary + in a constant expression keeps its value.
precision mediump float;
varying vec2 v_uv;
float weights[+2];

void main()
{
    int n = +1;
    n++;
    --n;
    vec2 p = -v_uv;
    mat2 m = +mat2(1.0);
    weights[0] = +p.x;
    weights[1] = float(n);
    gl_FragColor = vec4(m * p, weights[0], weights[1]);
}
