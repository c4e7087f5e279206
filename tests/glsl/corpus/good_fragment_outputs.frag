#version 100
// good-for: fragment_outputs
// Section 7.2: a shader may assign values to either gl_FragColor or gl_FragData.
precision mediump float;
varying vec2 v_uv;

void main()
{
    gl_FragData[0] = vec4(v_uv, 0.0, 1.0);
}
