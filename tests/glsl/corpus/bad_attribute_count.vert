#version 100
// device: es2-minimum
// 8 attribute slots: two mat4 attributes take all of them.
attribute mat4 a_model;
attribute mat4 a_view;
attribute vec4 a_position; // expect: attribute_count

void main()
{
    gl_Position = a_view * a_model * a_position;
}
