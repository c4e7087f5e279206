#version 100
// pair: good_invariance.vert
// Section 4.6.4: "The invariance of varyings that are declared in both the vertex and
// fragment shaders must match": v_uv is invariant in the vertex shader only.
precision mediump float;
varying vec2 v_uv; // expect: invariance
varying vec2 v_plain;

void main()
{
    gl_FragColor = vec4(v_uv + v_plain, 0.0, 1.0);
}
