#version 100
// good-for: appendix_a_loop
// Appendix A section 4 spells the loop expression loop_index++ / --; ++i and --i step the
// index the same way (constant iteration count), and drivers and dEQP accept them.
precision mediump float;
varying vec2 v_uv;

void main()
{
    float sum = 0.0;
    for (int i = 0; i < 4; ++i)
        sum += v_uv.x;
    for (float f = 4.0; f > 0.0; --f)
        sum += 0.125;
    gl_FragColor = vec4(sum);
}
