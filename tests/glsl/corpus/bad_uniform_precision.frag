#version 100
// pair: good_uniform_shared.vert
// Section 4.3.4: "types and precisions of uniforms with the same name must match" -- u_scale
// is highp in the vertex shader and mediump here, and both stages use it.
precision mediump float;
struct Light { mediump vec3 direction; mediump float intensity; };
uniform Light u_light;
uniform mediump float u_scale; // expect: uniform_mismatch
varying mediump float v_shade;

void main()
{
    gl_FragColor = vec4(u_light.direction * v_shade * u_scale, 1.0);
}
