#version 100
// good-for: comment
// Section 3.3 (phase 2) and 3.5: a comment is one space and keeps its new-lines, so a
// directive continues after a comment that spans lines.
precision mediump float;
#define SCALE /* a comment
                 over two lines */ 0.5

void main()
{
    gl_FragColor = vec4(SCALE); /* comments do not nest: /* still one comment */
}
