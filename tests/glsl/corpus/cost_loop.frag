#version 100
// Cost model: a constant-bound loop costs its body times its trip count.
precision mediump float;
uniform vec4 u_k;
varying vec4 v_a;

void main()
{
    vec4 x = v_a;
    for (int i = 0; i < 8; i++) {
        x = x * u_k + v_a;
    }
    gl_FragColor = x;
}
