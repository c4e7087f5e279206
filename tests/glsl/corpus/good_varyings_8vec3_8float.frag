#version 100
// good-for: varying_packing
// pair: good_varyings_8vec3_8float.vert
precision mediump float;
varying vec3 v_a0; varying vec3 v_a1; varying vec3 v_a2; varying vec3 v_a3;
varying vec3 v_a4; varying vec3 v_a5; varying vec3 v_a6; varying vec3 v_a7;
varying float v_b0; varying float v_b1; varying float v_b2; varying float v_b3;
varying float v_b4; varying float v_b5; varying float v_b6; varying float v_b7;

void main()
{
    vec3 s = v_a0 + v_a1 + v_a2 + v_a3 + v_a4 + v_a5 + v_a6 + v_a7;
    float f = v_b0 + v_b1 + v_b2 + v_b3 + v_b4 + v_b5 + v_b6 + v_b7;
    gl_FragColor = vec4(s, f);
}
