#version 100
// Test: the 2D texture u_tex as is.
precision mediump float;
uniform sampler2D u_tex;
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2D(u_tex, v_uv);
}
