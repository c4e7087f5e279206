#version 100
// Test: highp in a fragment shader without the GL_FRAGMENT_PRECISION_HIGH guard.
precision highp float;
varying vec2 v_uv;

void main()
{
    gl_FragColor = vec4(v_uv, 0.0, 1.0);
}
