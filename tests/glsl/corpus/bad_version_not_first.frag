precision mediump float;
// Section 3.4: #version must come before anything but comments and white space.
#version 100 // expect: version

void main()
{
    gl_FragColor = vec4(1.0);
}
