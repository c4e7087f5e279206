#version 100
// good-for: extension_unsupported extension_not_enabled
// An optional extension, used only where the device has it.
#ifdef GL_OES_standard_derivatives
#extension GL_OES_standard_derivatives : enable
#endif
precision mediump float;
varying vec2 v_uv;

void main()
{
#ifdef GL_OES_standard_derivatives
    float w = fwidth(v_uv.x);
#else
    float w = 0.01;
#endif
    gl_FragColor = vec4(smoothstep(0.5 - w, 0.5 + w, v_uv.x));
}
