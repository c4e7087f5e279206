#version 100
// device: xoom
// The unguarded highp is in an included file; the diagnostic must point there.
precision mediump float;
#include "highp_helper.glsl"
varying vec3 v_normal;

void main()
{
    gl_FragColor = vec4(precise_length(v_normal));
}
