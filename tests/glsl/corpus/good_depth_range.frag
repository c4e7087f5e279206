#version 100
// good-for: uniform_packing
// gl_DepthRange is a built-in uniform (highp inside glslang): using it is not a highp request.
precision mediump float;
varying float v_depth;

void main()
{
    float d = (v_depth - gl_DepthRange.near) / max(gl_DepthRange.diff, 0.001);
    gl_FragColor = vec4(d);
}
