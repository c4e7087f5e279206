#version 100
// good-for: extension_unknown
// Section 3.4: enable of an extension the compiler does not support is a warning, not an
// error ("Warn on the #extension if the extension extension_name is not supported").
#extension GL_XYZ_not_an_extension : enable
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
