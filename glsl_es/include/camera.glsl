// Camera-frame sampling shared by the background and cube-fold shaders.
//
// Default: u_camera holds the frame as RGB (the BGR frame is reordered on upload).
// CAMERA_YUV: u_luma holds Y as LUMINANCE, u_chroma the interleaved half-size chroma
// plane as LUMINANCE_ALPHA (.r = first byte, .a = second byte of each pair):
// NV12 order "uv" by default, NV21 order "vu" with CHROMA_VU. Converted with the
// BT.601 video-range matrix (Y in 16..235, Cb/Cr in 16..240).
// uv: texture coordinates, (0, 0) = top-left texel corner of the frame (rows uploaded top first).

#ifdef CAMERA_YUV
uniform sampler2D u_luma;
uniform sampler2D u_chroma;

vec3 camera_rgb(vec2 uv)
{
    float y = texture2D(u_luma, uv).r;
    vec4 c = texture2D(u_chroma, uv);
#ifdef CHROMA_VU
    float cr = c.r;
    float cb = c.a;
#else
    float cb = c.r;
    float cr = c.a;
#endif
    float yy = 1.164383 * (y - 0.062745);
    cb -= 0.501961;
    cr -= 0.501961;
    vec3 rgb = vec3(yy + 1.596027 * cr,
                    yy - 0.391762 * cb - 0.812968 * cr,
                    yy + 2.017232 * cb);
    return clamp(rgb, 0.0, 1.0);
}
#else
uniform sampler2D u_camera;

vec3 camera_rgb(vec2 uv)
{
    return texture2D(u_camera, uv).rgb;
}
#endif
