#version 100
// Section 3.1: '$' is not in the GLSL ES character set.
precision mediump float;

void main()
{
    float $price = 1.0; // expect: character_set
    gl_FragColor = vec4(1.0);
}
