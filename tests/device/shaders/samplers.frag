#version 100
// Test: 9 samplers (the ES 2.0 minimum has 8 texture units).
precision mediump float;
uniform sampler2D u_t0;
uniform sampler2D u_t1;
uniform sampler2D u_t2;
uniform sampler2D u_t3;
uniform sampler2D u_t4;
uniform sampler2D u_t5;
uniform sampler2D u_t6;
uniform sampler2D u_t7;
uniform sampler2D u_t8;
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2D(u_t0, v_uv) + texture2D(u_t1, v_uv) + texture2D(u_t2, v_uv) + texture2D(u_t3, v_uv) + texture2D(u_t4, v_uv) + texture2D(u_t5, v_uv) + texture2D(u_t6, v_uv) + texture2D(u_t7, v_uv) + texture2D(u_t8, v_uv);
}
