#version 100
// Cost model: 8 vec4 multiply-adds at highp.
precision highp float;
uniform vec4 u_k;
varying vec4 v_a;

void main()
{
    vec4 x = v_a;
    x = x * u_k + v_a; x = x * u_k + v_a; x = x * u_k + v_a; x = x * u_k + v_a;
    x = x * u_k + v_a; x = x * u_k + v_a; x = x * u_k + v_a; x = x * u_k + v_a;
    gl_FragColor = x;
}
