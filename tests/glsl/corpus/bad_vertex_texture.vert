#version 100
// device: harmony
// Tegra 2 has MAX_VERTEX_TEXTURE_IMAGE_UNITS = 0.
attribute vec4 a_position;
uniform sampler2D u_height;

void main()
{
    float h = texture2D(u_height, a_position.xy).r; // expect: vertex_texture_fetch
    gl_Position = a_position + vec4(0.0, 0.0, h, 0.0);
}
