#version 100
// Test: 9 vertex attributes (the ES 2.0 minimum has 8).
attribute vec4 a_0;
attribute vec4 a_1;
attribute vec4 a_2;
attribute vec4 a_3;
attribute vec4 a_4;
attribute vec4 a_5;
attribute vec4 a_6;
attribute vec4 a_7;
attribute vec2 a_position;
varying vec2 v_uv;

void main()
{
    vec4 s = a_0 + a_1 + a_2 + a_3 + a_4 + a_5 + a_6 + a_7;
    v_uv = s.xy;
    gl_Position = vec4(a_position, 0.0, 1.0);
}
