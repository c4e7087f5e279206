#version 100
// Section 4.6.1: "#pragma STDGL invariant(all)" makes every output of this stage invariant,
// v_uv included. Paired with bad_invariance_pragma.frag.
#pragma STDGL invariant(all)
attribute vec4 a_position;
varying vec2 v_uv;

void main()
{
    v_uv = a_position.xy;
    gl_Position = a_position;
}
