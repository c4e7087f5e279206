#version 100
// Background pass: samples the camera frame (RGB, or Y + interleaved chroma with
// CAMERA_YUV; see include/camera.glsl). The camera texture is NPOT (640x480):
// the renderer creates it with CLAMP_TO_EDGE and LINEAR, no mipmaps, which is the
// only NPOT setting core ES 2.0 samples (anything else is incomplete = black).

// highp where the device has it in fragment shaders (Droid, desktop, Mesa); mediump on
// Tegra 2. The code is written to stay finite and accurate at fp16 mediump either way.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif

#include "camera.glsl"

varying vec2 v_uv;

void main()
{
    gl_FragColor = vec4(camera_rgb(v_uv), 1.0);
}
