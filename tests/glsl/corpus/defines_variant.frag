#version 100
// Compiles only with TINT defined; the error line stays line 11 with defines injected.
precision mediump float;
varying vec2 v_uv;

void main()
{
#ifdef TINT
    gl_FragColor = vec4(v_uv, TINT, 1.0);
#else
    gl_FragColor = vec4(v_uv, no_tint_defined, 1.0);
#endif
}
