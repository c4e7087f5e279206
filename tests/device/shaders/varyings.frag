#version 100
// Test: reads the 9 varyings of varyings.vert.
precision mediump float;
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
    gl_FragColor = v_0 + v_1 + v_2 + v_3 + v_4 + v_5 + v_6 + v_7 + v_8;
}
