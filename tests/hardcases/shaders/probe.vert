#version 100
// Test-only vertex shader: one GL_POINT per test case, drawn on the pixel a_pixel (NDC), carrying
// two vec4 inputs to the fragment shader unchanged (a point has no interpolation to speak of).

attribute vec2 a_pixel;
attribute vec4 a_a;
attribute vec4 a_b;
varying vec4 v_a;
varying vec4 v_b;

void main()
{
    v_a = a_a;
    v_b = a_b;
    gl_Position = vec4(a_pixel, 0.0, 1.0);
}
