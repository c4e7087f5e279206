#version 100
// good-for: appendix_a_loop appendix_a_index
// Appendix A forms that are allowed: constant-bound for, loop-index array indexing.
precision mediump float;
uniform vec4 u_weights[4];
varying vec2 v_uv;

void main()
{
    vec4 sum = vec4(0.0);
    for (int i = 0; i < 4; i++) {
        sum += u_weights[i] * v_uv.x;
    }
    gl_FragColor = sum;
}
