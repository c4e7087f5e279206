#version 100
// Test: 4 vertex samplers; with combined.frag's 5, 9 units in all (the Droid has 8 combined).
attribute vec2 a_position;
uniform sampler2D u_v0;
uniform sampler2D u_v1;
uniform sampler2D u_v2;
uniform sampler2D u_v3;
varying vec2 v_uv;

void main()
{
    float h = texture2DLod(u_v0, vec2(0.5), 0.0).r + texture2DLod(u_v1, vec2(0.5), 0.0).r
        + texture2DLod(u_v2, vec2(0.5), 0.0).r + texture2DLod(u_v3, vec2(0.5), 0.0).r;
    v_uv = 0.5 * (a_position + 1.0);
    gl_Position = vec4(a_position, 0.25 * h, 1.0);
}
