#version 100
// pair: good_minimal.vert
// Section 4.6.4: "gl_FragCoord can only be declared invariant if and only if gl_Position is
// declared invariant" -- good_minimal.vert does not.
precision mediump float;
uniform sampler2D u_image;
varying vec2 v_uv;
invariant gl_FragCoord; // expect: invariance

void main()
{
    gl_FragColor = texture2D(u_image, v_uv) * gl_FragCoord.z;
}
