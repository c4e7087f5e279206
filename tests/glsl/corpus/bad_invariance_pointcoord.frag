#version 100
// pair: good_minimal.vert
// Section 4.6.4: gl_PointCoord may be invariant only if gl_PointSize is.
precision mediump float;
uniform sampler2D u_image;
varying vec2 v_uv;
invariant gl_PointCoord; // expect: invariance

void main()
{
    gl_FragColor = texture2D(u_image, v_uv + gl_PointCoord);
}
