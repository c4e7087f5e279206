// Depth in RGBA8 for devices without GL_OES_depth_texture (devices.md §4, the
// "RGBA shadows" fallback). The value packed is a linear depth already mapped to
// [0, 1) over the object's own depth range, so the useful bits are spent on the
// object's thickness, not on the whole frustum. With mediump only (Tegra 2, ~fp20)
// roughly the first two bytes carry information; that is ~1/65000 of the range.

// Every intermediate stays below 255, so the packing is finite in fp16 mediump (whose
// range ends at 65504, and whose guaranteed range is only 2^14): no d * 16581375.
const float PACK_MAX = 1.0 - 1.0 / 512.0;   // exact in fp16 / fp20; 1 - 1e-6 would round to 1

vec4 pack_depth(float d)
{
    float x = clamp(d, 0.0, PACK_MAX) * 255.0;
    vec4 enc;
    enc.x = floor(x);
    x = (x - enc.x) * 255.0;
    enc.y = floor(x);
    x = (x - enc.y) * 255.0;
    enc.z = floor(x);
    x = (x - enc.z) * 255.0;
    enc.w = floor(x);
    return enc / 255.0;
}

float unpack_depth(vec4 enc)
{
    // Horner form: no 1/16581375 constant (below fp16's smallest normal).
    return enc.x + (enc.y + (enc.z + enc.w / 255.0) / 255.0) / 255.0;
}
