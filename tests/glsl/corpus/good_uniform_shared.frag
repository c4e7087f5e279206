#version 100
// pair: good_uniform_shared.vert
// good-for: uniform_mismatch
// The same struct Light (name, members, precisions) as the vertex shader. u_scale has another
// precision here but only the vertex shader uses it: Mesa links that (a warning), as real
// Android apps expect.
precision mediump float;
struct Light { mediump vec3 direction; mediump float intensity; };
uniform Light u_light;
uniform mediump float u_scale;
varying mediump float v_shade;

void main()
{
    gl_FragColor = vec4(u_light.direction * v_shade, 1.0);
}
