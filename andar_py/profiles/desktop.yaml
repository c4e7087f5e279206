# A reference desktop GPU with no mobile limits: every rule passes, rates are generous
# placeholders. For reference renders and for comparing against the mobile profiles.
name: desktop
display_name: Desktop reference (no mobile limits)
gpu_name: any desktop GL 3.3 GPU
renderer: {value: immediate, source: unverified}

limits:
  MAX_TEXTURE_SIZE: {value: 16384, source: unverified}
  MAX_CUBE_MAP_TEXTURE_SIZE: {value: 16384, source: unverified}
  MAX_RENDERBUFFER_SIZE: {value: 16384, source: unverified}
  MAX_VIEWPORT_DIMS: {value: 16384, source: unverified}
  MAX_VERTEX_ATTRIBS: {value: 16, source: unverified}
  MAX_VERTEX_UNIFORM_VECTORS: {value: 4096, source: unverified}
  MAX_FRAGMENT_UNIFORM_VECTORS: {value: 4096, source: unverified}
  MAX_VARYING_VECTORS: {value: 32, source: unverified}
  MAX_VERTEX_TEXTURE_IMAGE_UNITS: {value: 16, source: unverified}
  MAX_TEXTURE_IMAGE_UNITS: {value: 32, source: unverified}
  MAX_COMBINED_TEXTURE_IMAGE_UNITS: {value: 64, source: unverified}

extensions:
  - {name: GL_OES_rgb8_rgba8, source: unverified}
  - {name: GL_OES_depth24, source: unverified}
  - {name: GL_OES_depth32, source: unverified}
  - {name: GL_OES_depth_texture, source: unverified}
  - {name: GL_OES_packed_depth_stencil, source: unverified}
  - {name: GL_OES_texture_npot, source: unverified}
  - {name: GL_OES_fragment_precision_high, source: unverified}
  - {name: GL_OES_texture_float, source: unverified}
  - {name: GL_OES_texture_float_linear, source: unverified}
  - {name: GL_OES_texture_half_float, source: unverified}
  - {name: GL_OES_texture_half_float_linear, source: unverified}
  - {name: GL_EXT_color_buffer_half_float, source: unverified}
  - {name: GL_OES_standard_derivatives, source: unverified}
  - {name: GL_OES_element_index_uint, source: unverified}
  - {name: GL_EXT_texture_filter_anisotropic, source: unverified}

precision:
  fragment_highp: {value: true, source: unverified}
  vertex_highp: {value: true, source: unverified}
  fragment_mediump_bits: {value: 32, source: "unverified (desktop GPUs run mediump at FP32)"}

depth:
  bits: {value: 24, source: unverified}
  renderbuffer_bits: {value: [16, 24, 32], source: unverified}
  stencil_bits: {value: 8, source: unverified}

formats:
  color_renderable: {value: [rgba4, rgb5_a1, rgb565, rgb8, rgba8, rgb16f, rgba16f, luminance16f, luminance_alpha16f, rgb32f, rgba32f, luminance32f, luminance_alpha32f], source: unverified}
  color_sampleable: {value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1, luminance16f, luminance_alpha16f, rgb16f, rgba16f, luminance32f, luminance_alpha32f, rgb32f, rgba32f], source: unverified}
  color_filterable: {value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1, luminance16f, luminance_alpha16f, rgb16f, rgba16f, luminance32f, luminance_alpha32f, rgb32f, rgba32f], source: unverified}
  depth_renderable: {value: [depth16, depth24, depth32], source: unverified}
  depth_sampleable: {value: [depth16, depth24, depth32], source: "GL_OES_depth_texture"}
  float_stored_as_half: {value: false, source: unverified}

npot:
  repeat: {value: true, source: "GL_OES_texture_npot"}
  mipmap: {value: true, source: "GL_OES_texture_npot"}

gpu:
  clock_mhz: {value: 1500, source: unverified}
  pipes: {value: 1024, source: unverified}
  fill_rate_mpix_s: {value: 100000, source: unverified}
  texel_rate_mtex_s: {value: 300000, source: unverified}
  triangle_rate_mtri_s: {value: 5000, source: unverified}
  bandwidth_gb_s: {value: 400, source: unverified}

cpu:
  cores: {value: 8, source: unverified}
  mhz: {value: 3500, source: unverified}
  neon: {value: false, source: "x86 (SIMD factor below)"}

display:
  width: {value: 1920, source: unverified}
  height: {value: 1080, source: unverified}
  refresh_hz: {value: 60, source: unverified}

driver:
  debug_build: {value: false, source: unverified}
  debug_factor: {value: 1.0, source: unverified}
  draw_overhead_us: {value: 5, source: unverified}
  call_overhead_us: {value: 0.3, source: unverified}
  frame_overhead_us: {value: 100, source: unverified}
  upload_mb_s: {value: 8000, source: unverified}
  tile_flush_us: {value: 5, source: unverified}
  readback_stall_us: {value: 200, source: unverified}

tracking:
  cycles_per_pixel: {value: 563.9, source: calibrated, fitted_to: "paper: reflection about 3 FPS on the Droid (shared by every profile; andar bench devices --fit)"}
  neon_speedup: {value: 1.0, source: unverified}

sources: {}
