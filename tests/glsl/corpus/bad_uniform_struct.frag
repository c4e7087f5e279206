#version 100
// pair: good_uniform_shared.vert
// Section 4.2.4: "Structures must have the same name, sequence of type names, and type
// definitions, and field names" -- this Light has another member.
precision mediump float;
struct Light { mediump vec3 direction; mediump float intensity; mediump float range; };
uniform Light u_light; // expect: uniform_mismatch
varying mediump float v_shade;

void main()
{
    gl_FragColor = vec4(u_light.direction * v_shade, 1.0);
}
