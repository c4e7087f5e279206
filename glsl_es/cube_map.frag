#version 100
// Cube-map construction: the projective divide s q / q, t q / q gives the same
// texel as texture2DProj; written out so the YUV variant can share it.

// highp where the device has it in fragment shaders (Droid, desktop, Mesa); mediump on
// Tegra 2. The code is written to stay finite and accurate at fp16 mediump either way.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif

#include "camera.glsl"

varying vec3 v_texcoord;

void main()
{
    vec2 uv = v_texcoord.xy / max(v_texcoord.z, 1.0e-3);
    gl_FragColor = vec4(camera_rgb(uv), 1.0);
}
