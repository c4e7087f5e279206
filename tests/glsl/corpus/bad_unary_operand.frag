#version 100
// Section 5.7: only field selection, ==, != and = apply to a structure; section 5.9: unary +
// and - take int or float values.
precision mediump float;
varying vec2 v_uv;
struct Pair { float a; float b; };

void main()
{
    Pair p = Pair(v_uv.x, v_uv.y);
    Pair q = +p; // expect: unary_operand
    gl_FragColor = vec4(q.a, q.b, 0.0, 1.0);
}
