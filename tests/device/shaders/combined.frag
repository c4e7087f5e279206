#version 100
// Test: 5 fragment samplers; with combined.vert's 4, 9 units in all (the Droid has 8 combined).
precision mediump float;
uniform sampler2D u_f0;
uniform sampler2D u_f1;
uniform sampler2D u_f2;
uniform sampler2D u_f3;
uniform sampler2D u_f4;
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2D(u_f0, v_uv) + texture2D(u_f1, v_uv) + texture2D(u_f2, v_uv)
        + texture2D(u_f3, v_uv) + texture2D(u_f4, v_uv);
}
