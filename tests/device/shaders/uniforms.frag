#version 100
// Test: 100 fragment uniform vectors (the Droid has 64).
precision mediump float;
uniform vec4 u_palette[100];
uniform int u_index;
varying vec2 v_uv;

void main()
{
    gl_FragColor = u_palette[99] + vec4(v_uv, 0.0, 0.0);
}
