#version 100
// Reflection pass (the paper's reflection shader): the eye ray is reflected about
// the interpolated normal and looks up the cube map folded from the camera frame.
// u_env_from_eye rotates eye-space directions into the cube map's frame, whose back
// face (-Z) lies behind the object (andar_py/render/fold.py, reflect_env_from_eye).
// FRESNEL mixes u_base and the reflection by Schlick's term with reflectance u_f0 at
// normal incidence.

// highp where the device has it in fragment shaders (Droid, desktop, Mesa); mediump on
// Tegra 2. The code is written to stay finite and accurate at fp16 mediump either way.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif

#include "safe.glsl"

uniform samplerCube u_env;
uniform mat3 u_env_from_eye;
uniform vec3 u_tint;
uniform vec3 u_light_dir;      // unit vector toward the light, eye space
uniform float u_highlight;     // strength of the light's specular highlight (0: none)
#ifdef FRESNEL
uniform vec3 u_base;
uniform float u_f0;
#endif

varying vec3 v_eye_position;
varying vec3 v_eye_normal;

void main()
{
    vec3 view = safe_normalize(v_eye_position, vec3(0.0, 0.0, -1.0));
    vec3 n = safe_normalize(v_eye_normal, -view);
    vec3 r = reflect(view, n);
    vec3 env = textureCube(u_env, u_env_from_eye * r).rgb * u_tint;
#ifdef FRESNEL
    float f = fresnel_schlick(clamp(dot(-view, n), 0.0, 1.0), u_f0);
    env = mix(u_base, env, f);
#endif
    // The light the cube map cannot hold (it is only the camera image): a highlight.
    env += vec3(u_highlight * pow(max(dot(r, u_light_dir), 0.0), 64.0));
    gl_FragColor = vec4(clamp(env, 0.0, 1.0), 1.0);
}
