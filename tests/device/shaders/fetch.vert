#version 100
// Test: vertex texture fetch (needs MAX_VERTEX_TEXTURE_IMAGE_UNITS > 0).
attribute vec2 a_position;
uniform sampler2D u_height;
varying vec2 v_uv;

void main()
{
    float h = texture2DLod(u_height, vec2(0.5), 0.0).r;
    v_uv = 0.5 * (a_position + 1.0);
    gl_Position = vec4(a_position, h, 1.0);
}
