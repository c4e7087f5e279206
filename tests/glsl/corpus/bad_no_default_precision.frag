#version 100
// A fragment shader must declare a default float precision (GLSL ES 1.00 §4.5.3).
varying vec2 v_uv; // expect: default_precision

void main()
{
    gl_FragColor = vec4(v_uv, 0.0, 1.0);
}
