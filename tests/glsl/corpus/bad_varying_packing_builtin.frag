#version 100
// gl_FragCoord counts against MAX_VARYING_VECTORS (Appendix A §7): 7 vec4 + vec2s overflow.
precision mediump float;
varying vec4 v_rows[7];
varying vec2 v_pair_a; // expect: varying_packing
varying vec2 v_pair_b;
varying vec2 v_pair_c;

void main()
{
    gl_FragColor = v_rows[0] + vec4(v_pair_a, v_pair_b) + vec4(v_pair_c, 0.0, 0.0) + gl_FragCoord;
}
