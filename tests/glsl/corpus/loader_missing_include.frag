#version 100
precision mediump float;
#include "no_such_file.glsl"

void main()
{
    gl_FragColor = vec4(1.0);
}
