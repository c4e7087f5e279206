#version 100
// A plain compile error on a known line (used with injected #defines too).
precision mediump float;
varying vec2 v_uv;

void main()
{
    gl_FragColor = vec4(v_uv, missing_value, 1.0); // expect: glslang
}
