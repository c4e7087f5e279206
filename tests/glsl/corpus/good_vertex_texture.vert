#version 100
// good-for: vertex_texture_fetch lookup_stage
// devices: droid desktop
// Vertex texture fetch where MAX_VERTEX_TEXTURE_IMAGE_UNITS > 0 (the Droid's SGX has 8);
// the *Lod lookups exist in the vertex language only (section 8.7).
attribute vec4 a_position;
uniform sampler2D u_height;

void main()
{
    float h = texture2DLod(u_height, a_position.xy, 0.0).r;
    gl_Position = a_position + vec4(0.0, 0.0, h, 0.0);
}
