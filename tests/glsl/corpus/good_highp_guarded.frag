#version 100
// good-for: fragment_highp default_precision
// highp only where the device defines GL_FRAGMENT_PRECISION_HIGH.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif
varying vec3 v_normal;

void main()
{
    gl_FragColor = vec4(normalize(v_normal) * 0.5 + 0.5, 1.0);
}
