#version 100
// Refraction, second pass (Wyman 2005, "An Approximate Image-Space Approach for
// Interactive Refraction"): front faces refract the eye ray with 1/eta, travel the
// object's thickness, refract out through the back-face normal from pass one, and
// look up the cube map. Depth of the back face comes from a depth texture
// (DEPTH_TEXTURE, window depth, linearised with u_clip) or from RGBA8 (DEPTH_PACKED).
// THICKNESS_DN blends d_V with the per-vertex d_N by the angle ratio theta_t/theta_i.
//
// Explicit fallbacks (never a zero vector into textureCube):
//   entry TIR (eta < 1)                -> the reflected ray
//   no back face at the pixel / zero thickness -> thin shell: exit along the eye ray
//   exit point off screen / behind eye -> exit along T1 (no second refraction)
//   exit TIR                           -> reflect T1 about the back normal (one bounce)
// Lengths are in dm (see object.vert: mediump may be fp16).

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
#endif

uniform samplerCube u_env;
uniform sampler2D u_back_normal;
uniform sampler2D u_back_depth;
uniform mat3 u_env_from_eye;
uniform vec3 u_proj_x;         // row 0 of the GL projection's 3x3 (P00, P01, P02)
uniform vec2 u_proj_y;         // (P11, P12); P10 = 0 and w = -z for a camera frustum
uniform vec2 u_viewport;       // framebuffer size, px
uniform vec2 u_clip;           // (near, far) of the projection, dm
uniform vec2 u_depth_range;    // packed depth: (nearest eye distance, 1 / range), dm
uniform float u_eta;           // index of refraction of the object (outside: 1.0)
uniform vec3 u_tint;
uniform vec3 u_light_dir;      // unit vector toward the light, eye space
uniform float u_highlight;     // strength of the light's specular highlight (0: none)
#ifdef FRESNEL
uniform float u_f0;
uniform mat3 u_reflect_from_eye;   // the reflection's map into the cube (a rotation)
#endif

varying vec3 v_eye_position;
varying vec3 v_eye_normal;
#ifdef THICKNESS_DN
varying float v_thickness_n;
#endif

// Linear eye distance (-z, dm) of the back face at texture coordinate uv.
float back_distance(vec2 uv)
{
#ifdef DEPTH_PACKED
    float d = unpack_depth(texture2D(u_back_depth, uv));
    return u_depth_range.x + d / u_depth_range.y;
#else
    float zw = texture2D(u_back_depth, uv).r * 2.0 - 1.0;
    // 2 n f / ((f + n) - zw (f - n)), divided through by 2 f so that no
    // intermediate leaves mediump's range (|x| < 2^14) for far planes of metres.
    float r = u_clip.x / u_clip.y;
    return u_clip.x / max(0.5 * (1.0 + r) - 0.5 * zw * (1.0 - r), 1.0e-4);
#endif
}

void main()
{
    vec3 view = safe_normalize(v_eye_position, vec3(0.0, 0.0, -1.0));
    vec3 n1 = safe_normalize(v_eye_normal, -view);
    vec3 reflected = reflect(view, n1);

    vec3 t1 = refract(view, n1, 1.0 / u_eta);
    vec3 exit_dir;
    if (dot(t1, t1) < 0.5) {
        exit_dir = reflected;                       // entry TIR
    } else {
        vec2 here = gl_FragCoord.xy / u_viewport;
        vec4 back_here = texture2D(u_back_normal, here);
        float thickness = back_distance(here) + v_eye_position.z;   // d_V along -z
        if (back_here.a < 0.5 || thickness <= 1.0e-3) {
            exit_dir = view;                        // no back face here: thin shell
        } else {
            // d_V measured along the eye ray rather than along -z.
            float d = thickness / max(-view.z, 0.05);
#ifdef THICKNESS_DN
            float cos_i = clamp(dot(-view, n1), 0.0, 1.0);
            float cos_t = clamp(dot(t1, -n1), 0.0, 1.0);
            float theta_i = acos(cos_i);
            float ratio = theta_i > 1.0e-2 ? acos(cos_t) / theta_i : 1.0 / u_eta;
            d = ratio * d + (1.0 - ratio) * v_thickness_n;
#endif
            vec3 p2 = v_eye_position + d * t1;
            float w = -p2.z;
            vec2 ndc = vec2(dot(u_proj_x, p2), u_proj_y.x * p2.y + u_proj_y.y * p2.z)
                       / max(w, 1.0e-3);
            vec2 uv2 = 0.5 * ndc + 0.5;
            vec4 back2 = texture2D(u_back_normal, clamp(uv2, 0.0, 1.0));
            bool on_screen = w > 1.0e-3 && all(greaterThanEqual(uv2, vec2(0.0)))
                             && all(lessThanEqual(uv2, vec2(1.0)));
            if (!on_screen || back2.a < 0.5) {
                exit_dir = t1;                      // exit point off screen / off the object
            } else {
                vec3 n2 = safe_normalize(back2.rgb * 2.0 - 1.0, -t1);
                vec3 t2 = refract(t1, -n2, u_eta);
                exit_dir = dot(t2, t2) < 0.5 ? reflect(t1, -n2) : t2;   // exit TIR
            }
        }
    }
    vec3 color = textureCube(u_env, u_env_from_eye * exit_dir).rgb * u_tint;
#ifdef FRESNEL
    float f = fresnel_schlick(clamp(dot(-view, n1), 0.0, 1.0), u_f0);
    color = mix(color, textureCube(u_env, u_reflect_from_eye * reflected).rgb, f);
#endif
    color += vec3(u_highlight * pow(max(dot(reflected, u_light_dir), 0.0), 64.0));
    gl_FragColor = vec4(clamp(color, 0.0, 1.0), 1.0);
}
