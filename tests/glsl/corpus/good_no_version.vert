// good-for: version
// No #version: a GLSL ES 1.00 shader (section 3.4).
attribute vec4 a_position;
varying vec2 v_uv;

void main()
{
    v_uv = a_position.xy;
    gl_Position = a_position;
}
