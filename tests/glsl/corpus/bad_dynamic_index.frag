#version 100
// Appendix A §5: uniform arrays only by constant-index-expressions in a fragment shader.
precision mediump float;
uniform vec4 u_palette[4];
uniform int u_pick;

void main()
{
    gl_FragColor = u_palette[u_pick]; // expect: appendix_a_index
}
