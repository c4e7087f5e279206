#version 100
// The bias overload of texture2D exists only in fragment shaders.
attribute vec4 a_position;
uniform sampler2D u_height;

void main()
{
    float h = texture2D(u_height, a_position.xy, 1.0).r; // expect: lookup_stage
    gl_Position = a_position * h;
}
