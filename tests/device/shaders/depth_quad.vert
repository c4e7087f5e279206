#version 100
// Test quad at NDC depth u_z (window depth 0.5 + 0.5 * u_z).
attribute vec2 a_position;
uniform float u_z;
varying vec2 v_uv;

void main()
{
    v_uv = 0.5 * (a_position + 1.0);
    gl_Position = vec4(a_position, u_z, 1.0);
}
