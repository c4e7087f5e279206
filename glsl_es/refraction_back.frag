#version 100
// Refraction, first pass (Wyman 2005): the object's back faces (front faces culled,
// nearest back face kept by the depth test). Default output: the eye-space normal
// of the back surface, 0.5 n + 0.5 in RGB, coverage in A. DEPTH_PACKED output
// instead: the back surface's linear depth, (-z - u_depth_range.x) * u_depth_range.y
// in [0, 1), packed into RGBA8 (devices without GL_OES_depth_texture).

// highp where the device has it in fragment shaders (Droid, desktop, Mesa); mediump on
// Tegra 2. The code is written to stay finite and accurate at fp16 mediump either way.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif

#include "safe.glsl"
#ifdef DEPTH_PACKED
#include "depth_pack.glsl"
uniform vec2 u_depth_range;    // (nearest eye distance, 1 / (farthest - nearest)), dm
#endif

varying vec3 v_eye_position;
varying vec3 v_eye_normal;

void main()
{
#ifdef DEPTH_PACKED
    float d = (-v_eye_position.z - u_depth_range.x) * u_depth_range.y;
    gl_FragColor = pack_depth(d);
#else
    vec3 view = safe_normalize(v_eye_position, vec3(0.0, 0.0, -1.0));
    vec3 n = safe_normalize(v_eye_normal, view);
    gl_FragColor = vec4(0.5 * n + 0.5, 1.0);
#endif
}
