#version 100
// Four vertex samplers (the Droid has 8 vertex, 8 fragment, 8 combined units).
attribute vec4 a_position;
uniform sampler2D u_height[4];
varying vec2 v_uv;

void main()
{
    v_uv = a_position.xy;
    float h = texture2D(u_height[0], v_uv).r + texture2D(u_height[3], v_uv).r;
    gl_Position = a_position + vec4(0.0, 0.0, h, 0.0);
}
