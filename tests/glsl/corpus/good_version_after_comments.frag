// good-for: version
/* Section 3.4: "The #version directive must occur in a compilation unit before anything
   else, except for comments and white space." */

#version 100
precision mediump float;

void main()
{
    gl_FragColor = vec4(1.0);
}
