// Depth in RGBA8 for devices without GL_OES_depth_texture (devices.md §4, the
// "RGBA shadows" fallback). The value packed is a linear depth already mapped to
// [0, 1) over the object's own depth range, so the useful bits are spent on the
// object's thickness, not on the whole frustum. With mediump only (Tegra 2, ~fp20)
// roughly the first two bytes carry information; that is ~1/65000 of the range.

const vec4 PACK_SHIFT = vec4(1.0, 255.0, 65025.0, 16581375.0);
const vec4 PACK_MASK = vec4(1.0 / 255.0, 1.0 / 255.0, 1.0 / 255.0, 0.0);

vec4 pack_depth(float d)
{
    vec4 enc = fract(clamp(d, 0.0, 0.999999) * PACK_SHIFT);
    // Remove from each byte what the next byte stores (the bit-shift correction).
    enc -= enc.yzww * PACK_MASK;
    return enc;
}

float unpack_depth(vec4 enc)
{
    return dot(enc, vec4(1.0, 1.0 / 255.0, 1.0 / 65025.0, 1.0 / 16581375.0));
}
