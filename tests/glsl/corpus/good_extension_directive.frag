#version 100
// good-for: extension_directive
// Section 3.4: "#extension all : behavior" takes warn and disable; the directives come before
// any non-preprocessor token. Macros are not expanded on #extension lines.
#define disable enable
#extension all : warn
#extension all : disable
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
