#version 100
// good-for: attribute_count
// The OpenGL ES 2.0 minimums (section 7.4): 8 attribute slots (a mat4 takes 4).
attribute mat4 a_model;
attribute vec4 a_position;
attribute vec3 a_normal;
attribute vec2 a_uv;
attribute float a_weight;
varying vec4 v_color;

void main()
{
    v_color = vec4(a_normal * a_weight, a_uv.x);
    gl_Position = a_model * a_position;
}
