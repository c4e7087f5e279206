#version 100
// Test: 9 vec4 varyings (the Droid and the ES 2.0 minimum have 8).
attribute vec2 a_position;
varying vec4 v_0;
varying vec4 v_1;
varying vec4 v_2;
varying vec4 v_3;
varying vec4 v_4;
varying vec4 v_5;
varying vec4 v_6;
varying vec4 v_7;
varying vec4 v_8;

void main()
{
    v_0 = vec4(float(0));
    v_1 = vec4(float(1));
    v_2 = vec4(float(2));
    v_3 = vec4(float(3));
    v_4 = vec4(float(4));
    v_5 = vec4(float(5));
    v_6 = vec4(float(6));
    v_7 = vec4(float(7));
    v_8 = vec4(float(8));
    gl_Position = vec4(a_position, 0.0, 1.0);
}
