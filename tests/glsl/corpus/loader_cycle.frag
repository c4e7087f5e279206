#version 100
// Includes cycle_a.glsl, which includes cycle_b.glsl, which includes cycle_a.glsl.
precision mediump float;
#include "cycle_a.glsl"

void main()
{
    gl_FragColor = vec4(1.0);
}
