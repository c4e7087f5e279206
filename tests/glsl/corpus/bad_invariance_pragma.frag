#version 100
// pair: helper_invariant_all.vert
// The vertex shader's pragma makes v_uv invariant there; here it is not (section 4.6.4).
precision mediump float;
varying vec2 v_uv; // expect: invariance

void main()
{
    gl_FragColor = vec4(v_uv, 0.0, 1.0);
}
