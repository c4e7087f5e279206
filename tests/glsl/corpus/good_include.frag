#version 100
// Helpers from include/, after the precision statement.
precision mediump float;
#include "helpers.glsl"
varying vec3 v_normal;

void main()
{
    gl_FragColor = vec4(half_lambert(v_normal, vec3(0.0, 0.0, 1.0)));
}
