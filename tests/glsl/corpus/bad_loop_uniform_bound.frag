#version 100
// Appendix A §4: the loop condition must compare the index with a constant expression.
precision mediump float;
uniform int u_count;

void main()
{
    float sum = 0.0;
    for (int i = 0; i < u_count; i++) { // expect: appendix_a_loop
        sum += 0.1;
    }
    gl_FragColor = vec4(sum);
}
