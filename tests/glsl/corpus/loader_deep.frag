#version 100
// deep_1.glsl ... deep_9.glsl include one another nine levels deep (the limit is 8).
precision mediump float;
#include "deep_1.glsl"

void main()
{
    gl_FragColor = vec4(1.0);
}
