#version 100
// good-for: varying_type varying_undeclared entry_point glslang
// pair: good_minimal.vert
precision mediump float;
uniform sampler2D u_image;
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2D(u_image, v_uv);
}
