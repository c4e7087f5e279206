#version 100
// Section 3.4, require: "Give an error on the #extension if ... all is specified."
#extension all : require // expect: extension_directive
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
