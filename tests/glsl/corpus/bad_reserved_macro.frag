#version 100
// Section 3.4: "All macro names prefixed with GL_ are also reserved."
#define GL_MY_SCALE 1.0 // expect: reserved_macro
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
