#version 100
// Appendix A §4: no while loops.
precision mediump float;
varying float v_x;

void main()
{
    float x = v_x;
    while (x < 1.0) { // expect: appendix_a_loop
        x += 0.25;
    }
    gl_FragColor = vec4(x);
}
