#version 100
// device: harmony
// Tegra 2's FP20 fragment units have no highp: unguarded highp fails to compile there.
precision highp float; // expect: fragment_highp
varying vec3 v_normal;

void main()
{
    gl_FragColor = vec4(normalize(v_normal), 1.0);
}
