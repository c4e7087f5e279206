#version 100
// Cost model: one direct texture read and one dependent read.
precision mediump float;
uniform sampler2D u_image;
varying vec2 v_uv;

void main()
{
    vec4 a = texture2D(u_image, v_uv);
    vec4 b = texture2D(u_image, a.xy * 0.5);
    gl_FragColor = a + b;
}
