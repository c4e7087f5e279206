#version 100
// Contact shadow: black with an alpha falling off smoothly from the footprint's centre;
// blended (SRC_ALPHA, ONE_MINUS_SRC_ALPHA) over the background, without depth writes.

// highp where the device has it (see diffuse.frag); the maths is fp16-safe either way.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif

uniform float u_strength;      // alpha at the centre, 0..1

varying vec2 v_local;

void main()
{
    float r = length(v_local);
    float a = u_strength * (1.0 - smoothstep(0.25, 1.0, r));
    gl_FragColor = vec4(0.0, 0.0, 0.0, a);
}
