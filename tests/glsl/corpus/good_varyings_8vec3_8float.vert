#version 100
// 8 vec3 + 8 float varyings: 16 vectors naively, 8 rows packed (the floats take column 3).
attribute vec4 a_position;
varying vec3 v_a0; varying vec3 v_a1; varying vec3 v_a2; varying vec3 v_a3;
varying vec3 v_a4; varying vec3 v_a5; varying vec3 v_a6; varying vec3 v_a7;
varying float v_b0; varying float v_b1; varying float v_b2; varying float v_b3;
varying float v_b4; varying float v_b5; varying float v_b6; varying float v_b7;

void main()
{
    vec3 p = a_position.xyz;
    v_a0 = p; v_a1 = p; v_a2 = p; v_a3 = p; v_a4 = p; v_a5 = p; v_a6 = p; v_a7 = p;
    v_b0 = p.x; v_b1 = p.x; v_b2 = p.x; v_b3 = p.x; v_b4 = p.x; v_b5 = p.x; v_b6 = p.x; v_b7 = p.x;
    gl_Position = a_position;
}
