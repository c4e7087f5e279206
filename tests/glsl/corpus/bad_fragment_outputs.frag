#version 100
// Section 7.2: "a shader may assign values to either gl_FragColor or gl_FragData, but not
// both" -- a static assignment counts even in a function that is never called.
precision mediump float;

void unused()
{
    gl_FragData[0] = vec4(0.0);
}

void main()
{
    gl_FragColor = vec4(1.0); // expect: fragment_outputs
}
