# The OpenGL ES 2.0 minimums (ES 2.0.25 spec, Table 6.18-6.20, quoted from memory): the
# smallest device the API allows. Rates are placeholders (a Droid-class part), unverified.
name: es2-minimum
display_name: OpenGL ES 2.0 spec minimums
gpu_name: any conformant ES 2.0 GPU
renderer: {value: immediate, source: unverified}

limits:
  MAX_TEXTURE_SIZE: {value: 64, source: "es2-spec Table 6.20 (from memory)"}
  MAX_CUBE_MAP_TEXTURE_SIZE: {value: 16, source: "es2-spec Table 6.20 (from memory)"}
  MAX_RENDERBUFFER_SIZE: {value: 1, source: "es2-spec Table 6.20 (from memory)"}
  MAX_VIEWPORT_DIMS: {value: 640, source: "es2-spec: at least the display size (display below)"}
  MAX_VERTEX_ATTRIBS: {value: 8, source: "es2-spec Table 6.20 (from memory)"}
  MAX_VERTEX_UNIFORM_VECTORS: {value: 128, source: "es2-spec Table 6.20 (from memory)"}
  MAX_FRAGMENT_UNIFORM_VECTORS: {value: 16, source: "es2-spec Table 6.20 (from memory)"}
  MAX_VARYING_VECTORS: {value: 8, source: "es2-spec Table 6.20 (from memory)"}
  MAX_VERTEX_TEXTURE_IMAGE_UNITS: {value: 0, source: "es2-spec Table 6.20 (from memory)"}
  MAX_TEXTURE_IMAGE_UNITS: {value: 8, source: "es2-spec Table 6.20 (from memory)"}
  MAX_COMBINED_TEXTURE_IMAGE_UNITS: {value: 8, source: "es2-spec Table 6.20 (from memory)"}

extensions: []

precision:
  fragment_highp: {value: false, source: "es2-spec: fragment highp optional"}
  vertex_highp: {value: true, source: "es2-spec: vertex highp required"}
  fragment_mediump_bits: {value: 16, source: "es2-spec mediump minimum (10-bit mantissa)"}

depth:
  bits: {value: 16, source: "es2-spec: DEPTH_COMPONENT16 required"}
  renderbuffer_bits: {value: [16], source: "es2-spec core"}
  stencil_bits: {value: 8, source: "es2-spec core STENCIL_INDEX8"}

formats:
  color_renderable: {value: [rgba4, rgb5_a1, rgb565], source: "es2-spec core renderable formats"}
  color_sampleable: {value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1], source: "es2-spec core"}
  color_filterable: {value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1], source: "es2-spec core"}
  depth_renderable: {value: [depth16], source: "es2-spec core"}
  depth_sampleable: {value: [], source: "es2-spec: needs GL_OES_depth_texture"}
  float_stored_as_half: {value: false, source: "no float textures"}

npot:
  repeat: {value: false, source: "es2-spec §3.8.2"}
  mipmap: {value: false, source: "es2-spec §3.8.2"}

gpu:
  clock_mhz: {value: 110, source: unverified}
  pipes: {value: 1, source: unverified}
  fill_rate_mpix_s: {value: 100, source: unverified}
  texel_rate_mtex_s: {value: 100, source: unverified}
  triangle_rate_mtri_s: {value: 5, source: unverified}
  bandwidth_gb_s: {value: 1.0, source: unverified}

cpu:
  cores: {value: 1, source: unverified}
  mhz: {value: 500, source: unverified}
  neon: {value: false, source: unverified}

display:
  width: {value: 640, source: unverified}
  height: {value: 480, source: unverified}
  refresh_hz: {value: 60, source: unverified}

driver:
  debug_build: {value: false, source: unverified}
  debug_factor: {value: 1.0, source: unverified}
  draw_overhead_us: {value: 100, source: unverified}
  call_overhead_us: {value: 5, source: unverified}
  frame_overhead_us: {value: 1000, source: unverified}
  upload_mb_s: {value: 100, source: unverified}
  tile_flush_us: {value: 200, source: unverified}
  readback_stall_us: {value: 2000, source: unverified}

tracking:
  cycles_per_pixel: {value: 563.9, source: calibrated, fitted_to: "paper: reflection about 3 FPS on the Droid (shared by every profile; andar bench devices --fit)"}
  neon_speedup: {value: 1.0, source: unverified}

sources:
  es2-spec: "OpenGL ES 2.0.25 specification, state tables (from memory)"
