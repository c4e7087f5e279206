#version 100
// good-for: character_set
// Section 3.1: the source character set is ASCII; compilers accept other characters inside
// comments (this one: café), which the validator reports as a warning only.
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
