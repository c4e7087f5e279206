#version 100
// texture2DLod exists only in vertex shaders in GLSL ES 1.00 (without EXT_shader_texture_lod).
precision mediump float;
uniform sampler2D u_image;
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2DLod(u_image, v_uv, 2.0); // expect: lookup_stage
}
