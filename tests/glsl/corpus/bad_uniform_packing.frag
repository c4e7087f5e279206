#version 100
// device: es2-minimum
// 16 fragment uniform vectors: a vec4[16] fills them, one more vec4 does not fit.
precision mediump float;
uniform vec4 u_table[16];
uniform vec4 u_extra; // expect: uniform_packing

void main()
{
    gl_FragColor = u_table[3] + u_extra;
}
