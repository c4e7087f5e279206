#version 100
// Test: requires GL_OES_standard_derivatives (the Droid has it, the Tegra 2 does not).
#extension GL_OES_standard_derivatives : require
precision mediump float;
varying vec2 v_uv;

void main()
{
    gl_FragColor = vec4(fwidth(v_uv), 0.0, 1.0);
}
