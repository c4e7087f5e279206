#version 100
// dFdx needs #extension GL_OES_standard_derivatives.
precision mediump float;
varying vec2 v_uv;

void main()
{
    gl_FragColor = vec4(dFdx(v_uv.x)); // expect: extension_not_enabled
}
