#version 100
// Section 6.1.1: no structure declaration in a return type either.
precision mediump float;

struct Color { vec4 rgba; } white() // expect: struct_in_signature
{
    return Color(vec4(1.0));
}

void main()
{
    gl_FragColor = white().rgba;
}
