#version 100
// 8 varying vectors on the Droid: a vec4[8] takes all of them, one more float cannot fit.
precision mediump float;
varying vec4 v_rows[8];
varying float v_extra; // expect: varying_packing

void main()
{
    gl_FragColor = v_rows[0] + v_rows[7] + vec4(v_extra);
}
