#version 100
// Test: a solid colour.
precision mediump float;
uniform vec4 u_color;
varying vec2 v_uv;

void main()
{
    gl_FragColor = u_color;
}
