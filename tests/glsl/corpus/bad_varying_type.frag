#version 100
// pair: good_minimal.vert
// v_uv is a vec2 in good_minimal.vert.
precision mediump float;
uniform sampler2D u_image;
varying vec3 v_uv;

void main()
{
    gl_FragColor = texture2D(u_image, v_uv.xy); // expect: varying_type
}
