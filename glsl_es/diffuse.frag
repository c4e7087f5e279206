#version 100
// Diffuse pass: Lambert shading with a light fixed in eye space plus ambient,
// for objects that neither reflect nor refract.

// highp where the device has it in fragment shaders (Droid, desktop, Mesa); mediump on
// Tegra 2. The code is written to stay finite and accurate at fp16 mediump either way.
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif

#include "safe.glsl"

uniform vec3 u_color;          // linear RGB albedo
uniform vec3 u_light_dir;      // unit vector toward the light, eye space
uniform float u_ambient;

varying vec3 v_eye_position;
varying vec3 v_eye_normal;

void main()
{
    vec3 to_eye = safe_normalize(-v_eye_position, vec3(0.0, 0.0, 1.0));
    vec3 n = safe_normalize(v_eye_normal, to_eye);
    float lambert = max(dot(n, u_light_dir), 0.0);
    vec3 h = safe_normalize(u_light_dir + to_eye, to_eye);
    float spec = pow(max(dot(n, h), 0.0), 32.0) * 0.25;
    vec3 rgb = u_color * (u_ambient + (1.0 - u_ambient) * lambert) + vec3(spec);
    gl_FragColor = vec4(clamp(rgb, 0.0, 1.0), 1.0);
}
