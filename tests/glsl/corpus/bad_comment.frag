#version 100
// Section 3.5: a /* comment must end.
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
/* never closed // expect: comment
