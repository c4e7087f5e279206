#version 100
// pair: good_minimal.vert
// v_tint is read here but good_minimal.vert never declares it.
precision mediump float;
uniform sampler2D u_image;
varying vec2 v_uv;
varying vec3 v_tint;

void main()
{
    vec4 c = texture2D(u_image, v_uv);
    gl_FragColor = vec4(c.rgb * v_tint, c.a); // expect: varying_undeclared
}
