#version 100
// good-for: reserved_macro
// Section 3.4: names containing "__" are reserved for future use (a warning); GL_ES and the
// other predefined macros can be tested but not redefined.
#define MY__SCALE 1.0
#ifdef GL_ES
precision mediump float;
#endif

void main()
{
    gl_FragColor = vec4(MY__SCALE);
}
