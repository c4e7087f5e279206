#version 100
// good-for: uniform_mismatch
// Sections 4.2.4 / 4.3.4: a uniform shared by both stages has one type and one precision.
struct Light { mediump vec3 direction; mediump float intensity; };
attribute vec4 a_position;
uniform Light u_light;
uniform highp float u_scale;
varying mediump float v_shade;

void main()
{
    v_shade = u_light.intensity * u_scale;
    gl_Position = a_position;
}
