#version 100
// device: harmony
// Tegra 2 has no GL_OES_standard_derivatives: the #extension must be guarded.
#extension GL_OES_standard_derivatives : enable // expect: extension_unsupported
precision mediump float;
varying vec2 v_uv;

void main()
{
    gl_FragColor = vec4(fwidth(v_uv.x));
}
