#version 100
// pair: good_invariance.vert
// good-for: invariance
// Section 4.6.4: the invariance of each varying matches the vertex shader's; gl_FragCoord is
// invariant because gl_Position is. The pragma (section 4.6.1) forces the *outputs* of this
// stage (gl_FragColor) to be invariant and leaves its varyings as declared.
#pragma STDGL invariant(all)
precision mediump float;
invariant varying vec2 v_uv;
varying vec2 v_plain;
invariant gl_FragCoord;

void main()
{
    gl_FragColor = vec4(v_uv + v_plain, gl_FragCoord.z, 1.0);
}
