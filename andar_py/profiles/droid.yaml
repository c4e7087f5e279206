# Motorola Droid (A855): TI OMAP3430, PowerVR SGX530 (Series5), Android 2.0-2.2.
# Every number is {value, source}. Source tags [Sn] refer to reference/devices.md of the
# project's research notes (listed under `sources:` below); "unverified" marks a commonly
# reported value that could not be checked; "inferred" shows working from cited facts;
# "calibrated" marks a parameter fitted to a figure named in `fitted_to`.
name: droid
display_name: Motorola Droid (OMAP3430, PowerVR SGX530)
gpu_name: PowerVR SGX530
renderer: {value: tile_based, source: "[S1] [S4] [S31]"}

limits:
  MAX_TEXTURE_SIZE: {value: 2048, source: "[S1]"}
  MAX_CUBE_MAP_TEXTURE_SIZE: {value: 2048, source: unverified}
  MAX_RENDERBUFFER_SIZE: {value: 2048, source: "inferred from [S1] (frame buffer max 2048x2048)"}
  MAX_VIEWPORT_DIMS: {value: 2048, source: "inferred from [S1]"}
  MAX_VERTEX_ATTRIBS: {value: 16, source: unverified}
  MAX_VERTEX_UNIFORM_VECTORS: {value: 128, source: unverified}
  MAX_FRAGMENT_UNIFORM_VECTORS: {value: 64, source: unverified}
  MAX_VARYING_VECTORS: {value: 8, source: unverified}
  MAX_VERTEX_TEXTURE_IMAGE_UNITS: {value: 8, source: "unverified (Android SGX drivers; 0 on iOS [S5])"}
  MAX_TEXTURE_IMAGE_UNITS: {value: 8, source: "unverified (SGX540 sibling [S4])"}
  MAX_COMBINED_TEXTURE_IMAGE_UNITS: {value: 8, source: "inferred from [S4]"}

# GL_OES_depth_texture is left out: unknown for the Droid's 2009-10 driver, and the paper's
# depth renders came out solid black.
extensions:
  - {name: GL_OES_rgb8_rgba8, source: "[S11]"}
  - {name: GL_OES_depth24, source: "[S11]"}
  - {name: GL_OES_stencil8, source: "[S11]"}
  - {name: GL_OES_compressed_ETC1_RGB8_texture, source: "[S11]"}
  - {name: GL_OES_EGL_image, source: "[S11]"}
  - {name: GL_OES_mapbuffer, source: "[S11]"}
  - {name: GL_IMG_texture_npot, source: "[S23]"}
  - {name: GL_IMG_texture_compression_pvrtc, source: "[S1]"}
  - {name: GL_OES_fragment_precision_high, source: unverified}
  - {name: GL_OES_texture_float, source: unverified}
  - {name: GL_OES_texture_half_float, source: unverified}
  - {name: GL_OES_standard_derivatives, source: unverified}
  - {name: GL_OES_packed_depth_stencil, source: unverified}
  - {name: GL_OES_element_index_uint, source: unverified}
  - {name: GL_EXT_texture_format_BGRA8888, source: unverified}

precision:
  fragment_highp: {value: true, source: "[S6] (USSE is FP32); extension unverified for this driver"}
  vertex_highp: {value: true, source: "[S6]"}
  fragment_mediump_bits: {value: 16, source: "unverified; [S9] flags SGX530 precision as poor"}

depth:
  bits: {value: 24, source: "[S11] (GL_OES_depth24)"}
  renderbuffer_bits: {value: [16, 24], source: "ES 2.0 core DEPTH_COMPONENT16 + [S11] GL_OES_depth24"}
  stencil_bits: {value: 8, source: "[S1] [S11]"}

formats:
  color_renderable: {value: [rgba4, rgb5_a1, rgb565, rgb8, rgba8], source: "ES 2.0 core + GL_OES_rgb8_rgba8 [S11]"}
  color_sampleable:
    value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1, luminance16f, luminance_alpha16f, rgb16f, rgba16f, luminance32f, luminance_alpha32f, rgb32f, rgba32f]
    source: "ES 2.0 core; float/half-float via GL_OES_texture_float/half_float (unverified)"
  color_filterable: {value: [alpha8, luminance8, luminance_alpha8, rgb8, rgba8, rgb565, rgba4, rgb5_a1], source: "ES 2.0 core; no OES_texture_float_linear known [devices.md §4] (unverified)"}
  depth_renderable: {value: [depth16, depth24], source: "ES 2.0 core + [S11]"}
  depth_sampleable: {value: [], source: "GL_OES_depth_texture not exposed (unknown for this driver)"}
  float_stored_as_half: {value: false, source: unverified}

npot:
  repeat: {value: false, source: "[S21] (no OES_texture_npot on Series5), [S23]"}
  mipmap: {value: true, source: "[S23] GL_IMG_texture_npot (glGenerateMipmap on NPOT, CLAMP_TO_EDGE only)"}

gpu:
  clock_mhz: {value: 110, source: "[S27]"}
  pipes: {value: 2, source: "[S27] (2 USSE pipes, unified vertex+pixel)"}
  fill_rate_mpix_s: {value: 110, source: "inferred (about 1 pixel/clk/TMU at 110 MHz)"}
  texel_rate_mtex_s: {value: 110, source: "inferred from [S27] (1 TMU at 110 MHz)"}
  triangle_rate_mtri_s: {value: 7, source: "inferred from [S11] (14 MPolys/s marketing at 200 MHz)"}
  bandwidth_gb_s: {value: 1.33, source: "[S27] (32-bit LPDDR1 at 166 MHz), arithmetic inferred"}

cpu:
  cores: {value: 1, source: "[S32]"}
  mhz: {value: 550, source: "[S32]"}
  neon: {value: true, source: "[S34]"}

display:
  width: {value: 854, source: paper}
  height: {value: 480, source: paper}
  refresh_hz: {value: 60, source: unverified}

driver:
  debug_build: {value: false, source: "retail Android 2.x build"}
  debug_factor: {value: 1.0, source: "not a debug build"}
  draw_overhead_us: {value: 120, source: "unverified (driver validation + state emission on a 550 MHz A8)"}
  call_overhead_us: {value: 6, source: unverified}
  frame_overhead_us: {value: 1500, source: "unverified (eglSwapBuffers + tile accelerator kick)"}
  upload_mb_s: {value: 60, source: "unverified (CPU copy + SGX texture twiddling on upload)"}
  tile_flush_us: {value: 1500, source: "unverified (tile accelerator flush / pipeline drain per render-target switch)"}
  readback_stall_us: {value: 3000, source: "unverified ([S42]-style full flush on glReadPixels)"}

tracking:
  cycles_per_pixel: {value: 563.9, source: calibrated, fitted_to: "paper: reflection about 3 FPS on the Droid, on the recorded reflection frame of the bench scene at 854x480 without shadows (single core shared by the tracking and render threads; andar bench devices --fit)"}
  neon_speedup: {value: 1.0, source: "ARToolKit's C labelling is scalar code; NEON left unused (unverified)"}

sources:
  S1: "TI SGX530 subsystem chapter (AM335x / TMS320C6A816x TRM)"
  S4: "BlackBerry, Understand the PowerVR SGX540 platform"
  S5: "Shaderific GLSL constants"
  S6: "Imagination, Demystifying Precision"
  S9: "PPSSPP GL feature detection (SGX 530/540 precision bug)"
  S11: "rbgrn.net, Hands-On Motorola Droid OpenGL ES Specs"
  S21: "Imagination, GL_OES_texture_npot supported hardware"
  S23: "Imagination, GL_IMG_texture_npot"
  S27: "AnandTech, Motorola Droid X review p.4-5"
  S31: "Apple, OpenGL ES hardware platform guide (SGX = TBDR)"
  S32: "androidheadlines, High-end Android GPU showdown (Droid 550 MHz)"
  S34: "AnandTech, Droid 3 review p.10 (cpuinfo)"
  S42: "NVIDIA Tegra GLES tips: avoid reading back the framebuffer"
  paper: "the 2011 AndAR shaders paper (seed)"
