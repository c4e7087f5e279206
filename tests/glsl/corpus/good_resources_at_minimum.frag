#version 100
// pair: good_resources_at_minimum.vert
// good-for: sampler_count combined_sampler_count uniform_packing
// The OpenGL ES 2.0 minimums (section 7.4): 8 texture units, 16 fragment uniform vectors
// (8 samplers + 8 vec4 rows under the Appendix A section 7 packing).
precision mediump float;
uniform sampler2D u_t0; uniform sampler2D u_t1; uniform sampler2D u_t2; uniform sampler2D u_t3;
uniform sampler2D u_t4; uniform sampler2D u_t5; uniform sampler2D u_t6; uniform sampler2D u_t7;
uniform vec4 u_tint[7];
varying vec4 v_color;

void main()
{
    vec2 uv = v_color.xy;
    vec4 sum = texture2D(u_t0, uv) + texture2D(u_t1, uv) + texture2D(u_t2, uv)
        + texture2D(u_t3, uv) + texture2D(u_t4, uv) + texture2D(u_t5, uv)
        + texture2D(u_t6, uv) + texture2D(u_t7, uv);
    gl_FragColor = sum * u_tint[0] * u_tint[6];
}
