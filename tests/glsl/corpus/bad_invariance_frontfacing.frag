#version 100
// Section 4.6.4: "It is an error to declare gl_FrontFacing as invariant."
precision mediump float;
invariant gl_FrontFacing; // expect: invariance

void main()
{
    gl_FragColor = gl_FrontFacing ? vec4(1.0) : vec4(0.0);
}
