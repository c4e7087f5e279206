#version 100
// pair: helper_vertex_samplers.vert
// 4 vertex + 5 fragment samplers = 9 texture units > MAX_COMBINED_TEXTURE_IMAGE_UNITS 8.
precision mediump float;
uniform sampler2D u_detail[4];
uniform sampler2D u_mask; // expect: combined_sampler_count
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2D(u_detail[0], v_uv) * texture2D(u_mask, v_uv);
}
