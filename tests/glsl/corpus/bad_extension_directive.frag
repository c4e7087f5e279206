#version 100
// Section 3.4: "the extension directives must occur before any non-preprocessor tokens".
precision mediump float;
#extension all : warn // expect: extension_directive

void main()
{
    gl_FragColor = vec4(1.0);
}
