#version 100
// device: es2-minimum
// 8 fragment texture units: a ninth sampler does not fit.
precision mediump float;
uniform sampler2D u_layers[8];
uniform sampler2D u_mask; // expect: sampler_count
varying vec2 v_uv;

void main()
{
    gl_FragColor = texture2D(u_layers[0], v_uv) * texture2D(u_mask, v_uv);
}
