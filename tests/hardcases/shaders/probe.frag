#version 100
// Test-only fragment shader: evaluates one of the shipped include files' functions (or a GLSL
// built-in the shipped shaders rely on) on the inputs v_a, v_b and writes the result to a float
// render target. One PROBE_* define picks the operation (see tests/hardcases/test_shading_gl.py).

// PROBE_MEDIUMP evaluates in mediump, as every shipped object shader declares (Mesa's llvmpipe
// runs mediump as fp16); by default highp, to check the formulas themselves.
#if defined(GL_FRAGMENT_PRECISION_HIGH) && !defined(PROBE_MEDIUMP)
precision highp float;
#else
precision mediump float;
#endif

#include "safe.glsl"
#include "depth_pack.glsl"

varying vec4 v_a;
varying vec4 v_b;

void main()
{
#if defined(PROBE_SAFE_NORMALIZE)
    // a.xyz = v, b.xyz = fallback
    gl_FragColor = vec4(safe_normalize(v_a.xyz, v_b.xyz), 0.0);
#elif defined(PROBE_REFLECT)
    // a.xyz = incident (normalised like the shaders do), b.xyz = normal (safe-normalised)
    vec3 i = safe_normalize(v_a.xyz, vec3(0.0, 0.0, -1.0));
    vec3 n = safe_normalize(v_b.xyz, -i);
    gl_FragColor = vec4(reflect(i, n), 0.0);
#elif defined(PROBE_REFRACT)
    // a.xyz = incident, b.xyz = normal, a.w = eta ratio; w of the output = dot(t, t)
    vec3 i = safe_normalize(v_a.xyz, vec3(0.0, 0.0, -1.0));
    vec3 n = safe_normalize(v_b.xyz, -i);
    vec3 t = refract(i, n, v_a.w);
    gl_FragColor = vec4(t, dot(t, t));
#elif defined(PROBE_FRESNEL)
    // a.x = cos(theta), a.y = f0
    gl_FragColor = vec4(fresnel_schlick(v_a.x, v_a.y), 0.0, 0.0, 0.0);
#elif defined(PROBE_PACK)
    // a.x = depth in [0, 1]
    gl_FragColor = pack_depth(v_a.x);
#elif defined(PROBE_UNPACK)
    // a = packed RGBA (each channel k / 255)
    gl_FragColor = vec4(unpack_depth(v_a), 0.0, 0.0, 0.0);
#else
    gl_FragColor = vec4(0.0);
#endif
}
