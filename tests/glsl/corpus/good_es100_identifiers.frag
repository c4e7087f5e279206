#version 100
// good-for: glslang
// Section 3.7 lists every keyword and reserved word of GLSL ES 1.00; case, active, common,
// filter, partition and samplerCubeArray are not among them (later GLSL versions took them).
precision mediump float;
varying vec2 v_uv;

struct Sample { float filter; float partition; };

float common(float active) { return active * 0.5; }

void main()
{
    float case = v_uv.x;
    float samplerCubeArray = v_uv.y;
    Sample s = Sample(case, samplerCubeArray);
    gl_FragColor = vec4(common(s.filter + s.partition));
}
