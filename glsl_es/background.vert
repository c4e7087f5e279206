#version 100
// Background pass: the camera frame as a full-screen quad.
// a_position is in NDC; the frame's top row (image y = 0) must land at the top of
// the screen, and GL's NDC y points up, so t = (1 - y) / 2.

attribute vec2 a_position;
varying vec2 v_uv;

void main()
{
    v_uv = vec2(0.5 * (a_position.x + 1.0), 0.5 * (1.0 - a_position.y));
    gl_Position = vec4(a_position, 0.0, 1.0);
}
