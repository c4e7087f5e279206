# Motorola Xoom (MZ600): NVIDIA Tegra 2 (AP20H), ULP GeForce, Android 3.0 (early-2011 driver).
# Every number is {value, source}; tags [Sn] are listed under `sources:` below. "unverified" marks
# a commonly reported value that could not be checked; "calibrated" marks a fitted parameter.
name: xoom
display_name: Motorola Xoom (NVIDIA Tegra 2 AP20H)
gpu_name: NVIDIA ULP GeForce (Tegra 2)
renderer: {value: immediate, source: "inferred from [S8] [S25] (no TBDR claims anywhere)"}

limits:
  MAX_TEXTURE_SIZE: {value: 2048, source: "[S2] [S3]"}
  MAX_CUBE_MAP_TEXTURE_SIZE: {value: 2048, source: "[S2] [S3]"}
  MAX_RENDERBUFFER_SIZE: {value: 3839, source: "[S2] [S3]"}
  MAX_VIEWPORT_DIMS: {value: 3839, source: "[S2]"}
  MAX_VERTEX_ATTRIBS: {value: 16, source: "[S2] [S3]"}
  MAX_VERTEX_UNIFORM_VECTORS: {value: 256, source: "[S2] [S3]"}
  MAX_FRAGMENT_UNIFORM_VECTORS: {value: 1024, source: "[S2] [S3]"}
  MAX_VARYING_VECTORS: {value: 15, source: "[S2] [S3]"}
  MAX_VERTEX_TEXTURE_IMAGE_UNITS: {value: 0, source: "[S2] [S3]"}
  MAX_TEXTURE_IMAGE_UNITS: {value: 16, source: "[S2] [S3]"}
  MAX_COMBINED_TEXTURE_IMAGE_UNITS: {value: 16, source: "[S2] [S3]"}

# Tegra family baseline [S19] + [S22]. Left out on purpose: GL_OES_depth_texture,
# GL_OES_packed_depth_stencil, GL_OES_depth24, GL_OES_texture_npot,
# GL_OES_fragment_precision_high, GL_NV_texture_npot_2D_mipmap (spec dated 2011-04 [S14]).
extensions:
  - {name: GL_OES_rgb8_rgba8, source: "[S19] [S22]"}
  - {name: GL_OES_fbo_render_mipmap, source: "[S22]"}
  - {name: GL_NV_depth_nonlinear, source: "[S19] (Tegra 1), Tegra 2 inferred"}
  - {name: GL_OES_EGL_image, source: "[S19] [S22]"}
  - {name: GL_OES_EGL_image_external, source: "[S22]"}
  - {name: GL_OES_EGL_sync, source: "[S22]"}
  - {name: GL_OES_vertex_half_float, source: "[S22]"}
  - {name: GL_NV_coverage_sample, source: "[S19]"}
  - {name: GL_OES_mapbuffer, source: "[S22]"}
  - {name: GL_OES_texture_half_float, source: "[S19] [S22]"}
  - {name: GL_OES_texture_float, source: "[S22] (stored as 16-bit float)"}
  - {name: GL_OES_compressed_ETC1_RGB8_texture, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_compression_latc, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_compression_s3tc, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_compression_dxt1, source: "[S22]"}
  - {name: GL_EXT_texture_filter_anisotropic, source: "[S19] [S2]"}
  - {name: GL_NV_read_buffer, source: "[S19]"}
  - {name: GL_NV_shader_framebuffer_fetch, source: "[S19]"}
  - {name: GL_NV_fbo_color_attachments, source: "[S19]"}
  - {name: GL_EXT_bgra, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_format_BGRA8888, source: "[S22]"}

precision:
  fragment_highp: {value: false, source: "inferred from [S7] [S8] (FP20 pixel shaders)"}
  vertex_highp: {value: true, source: "inferred (separate FP32 vertex units [S8])"}
  fragment_mediump_bits: {value: 20, source: "inferred from [S7] (FP20)"}

depth:
  bits: {value: 16, source: "[S12] [S13]"}
  renderbuffer_bits: {value: [16], source: "[S12] [S13] (no GL_OES_depth24)"}
  stencil_bits: {value: 8, source: "[S16] (separate stencil renderbuffer only)"}

formats:
  color_renderable: {value: [rgba4, rgb5_a1, rgb565, rgb8, rgba8], source: "ES 2.0 core + GL_OES_rgb8_rgba8 [S22]; no half-float colour buffers listed (unverified)"}
  color_sampleable:
    value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1, luminance16f, luminance_alpha16f, rgb16f, rgba16f, luminance32f, luminance_alpha32f, rgb32f, rgba32f]
    source: "ES 2.0 core + GL_OES_texture_half_float / GL_OES_texture_float [S22]"
  color_filterable: {value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1], source: "ES 2.0 core; float linear filtering not listed in [S22] (unverified)"}
  depth_renderable: {value: [depth16], source: "[S12] [S13]"}
  depth_sampleable: {value: [], source: "no GL_OES_depth_texture before Tegra 4 [S7] [S19] [S20]"}
  float_stored_as_half: {value: true, source: "[S22] (OES_texture_float converted to 16-bit float internally)"}

npot:
  repeat: {value: false, source: "ES 2.0 core; no GL_OES_texture_npot [S19] [S22]"}
  mipmap: {value: false, source: "GL_NV_texture_npot_2D_mipmap only from 2011-04 drivers [S14]"}

gpu:
  clock_mhz: {value: 300, source: "[S8] [S28] (AP20H)"}
  pipes: {value: 4, source: "[S8] (4 pixel shader units, 1 MAD/clk each)"}
  fill_rate_mpix_s: {value: 1200, source: "[S25] [S29] (4 ROPs x 300 MHz)"}
  texel_rate_mtex_s: {value: 130, source: "[S30] (measured GLBenchmark 2.0 texture fetch fill on the Xoom)"}
  triangle_rate_mtri_s: {value: 15.1, source: "[S30] (measured textured triangles)"}
  bandwidth_gb_s: {value: 2.4, source: "[S26b] [S28] (32-bit LPDDR2 at 600 MT/s)"}

cpu:
  cores: {value: 2, source: "[S28] [S36]"}
  mhz: {value: 1000, source: "[S36]"}
  neon: {value: false, source: "[S34] (vfpv3d16 only)"}

display:
  width: {value: 1280, source: "paper [S36]"}
  height: {value: 800, source: "paper [S36]"}
  refresh_hz: {value: 60, source: "paper (60 FPS is the vsync cap)"}

driver:
  debug_build: {value: false, source: "retail Android 3.0 build"}
  debug_factor: {value: 1.0, source: "not a debug build"}
  draw_overhead_us: {value: 60, source: "unverified (driver validation on a 1 GHz A9)"}
  call_overhead_us: {value: 3, source: unverified}
  frame_overhead_us: {value: 1000, source: "unverified (eglSwapBuffers)"}
  upload_mb_s: {value: 400, source: "unverified (CPU copy on a 1 GHz A9 into LPDDR2)"}
  tile_flush_us: {value: 150, source: "unverified (IMR: pipeline flush + cache write-back per switch)"}
  readback_stall_us: {value: 2000, source: "[S42] (full pipeline flush), duration unverified"}

tracking:
  cycles_per_pixel: {value: 563.9, source: calibrated, fitted_to: "paper: reflection about 3 FPS on the Droid (shared by every profile; an algorithm property; andar bench devices --fit)"}
  neon_speedup: {value: 1.0, source: "no NEON on Tegra 2 [S34]"}

sources:
  S2: "NVIDIA GameWorks, Tegra OpenGL ES Limits"
  S3: "2011-10-28 GLES2 limits dump"
  S7: "NVIDIA Tegra 4 whitepaper p.11"
  S8: "AnandTech, Tegra 3 architecture p.2 (Tegra 2 units and clock)"
  S12: "Android app source: Tegra 2 has no depth buffer larger than 16 bits"
  S13: "cocos2d-x PR #11553 (no GL_OES_depth24 on Tegra)"
  S14: "Khronos, NV_texture_npot_2D_mipmap (2011-04-04)"
  S16: "Ejecta-X issue #79 (no OES_packed_depth_stencil on Tegra 1-4)"
  S19: "Zune HD (Tegra 1) OpenGL ES 2.0 extension list"
  S20: "flatlib, Tegra 4 GL extension list"
  S22: "NVIDIA GameWorks, Tegra-Supported OpenGL ES 2.0 Extensions"
  S25: "Fudzilla via techspy, Tegra 2 GPU detailed"
  S26b: "AnandTech, NVIDIA's Tegra 2 take two p.4"
  S28: "Tegra 2 SKU table"
  S29: "sysrqmts GPU DB, Tegra 2"
  S30: "AnandTech iPad 2 GPU numbers (Xoom GLBenchmark 2.0)"
  S34: "AnandTech, Droid 3 review p.10 (cpuinfo)"
  S36: "hardwarezone, Xoom 2 review table (Xoom specs)"
  S42: "NVIDIA Tegra GLES tips: avoid reading back the framebuffer"
  paper: "the 2011 AndAR shaders paper (seed)"
