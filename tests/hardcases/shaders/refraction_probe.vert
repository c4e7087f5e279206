#version 100
// Test-only vertex shader for glsl_es/refraction.frag: one GL_POINT per test case on pixel
// a_pixel (NDC), with the eye-space position and normal of that fragment given directly.

attribute vec2 a_pixel;
attribute vec3 a_eye_position;
attribute vec3 a_eye_normal;
varying vec3 v_eye_position;
varying vec3 v_eye_normal;

void main()
{
    v_eye_position = a_eye_position;
    v_eye_normal = a_eye_normal;
    gl_Position = vec4(a_pixel, 0.0, 1.0);
}
