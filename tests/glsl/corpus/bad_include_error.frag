#version 100
// The compile error is on line 4 of include/broken_helper.glsl.
precision mediump float;
#include "broken_helper.glsl"

void main()
{
    gl_FragColor = vec4(broken(1.0));
}
