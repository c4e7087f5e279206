#version 100
// good-for: invariance
// Section 4.6.1: an output made invariant by re-declaration or in its declaration.
attribute vec4 a_position;
invariant varying vec2 v_uv;
varying vec2 v_plain;
invariant gl_Position;

void main()
{
    v_uv = a_position.xy;
    v_plain = a_position.zw;
    gl_Position = a_position;
}
