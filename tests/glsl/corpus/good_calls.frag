#version 100
// good-for: recursion
// Section 6.1: calls form no cycle (a function called twice is not recursion).
precision mediump float;
varying vec2 v_uv;

float square(float x) { return x * x; }
float length2(vec2 p) { return square(p.x) + square(p.y); }

void main()
{
    gl_FragColor = vec4(length2(v_uv));
}
