#version 100
// Section 3.4: require of an unsupported extension: "Give an error on the #extension".
#extension GL_XYZ_not_an_extension : require // expect: extension_unknown
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
