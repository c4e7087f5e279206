#version 100
// Test: the cube map u_env along +x.
precision mediump float;
uniform samplerCube u_env;
varying vec2 v_uv;

void main()
{
    gl_FragColor = textureCube(u_env, vec3(1.0, v_uv.y - 0.5, v_uv.x - 0.5));
}
