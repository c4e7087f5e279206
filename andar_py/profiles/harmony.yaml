# NVIDIA Harmony Tegra 2 developer kit (T20), NVIDIA's own Android build, run in debug mode.
# Same silicon family as the Xoom: this file starts from xoom.yaml (`base:`) and overrides only
# what differs. Every number is {value, source}; "calibrated" marks a fitted parameter.
base: xoom
name: harmony
display_name: NVIDIA Harmony Tegra 2 dev kit (T20, debug build)
gpu_name: NVIDIA ULP GeForce (Tegra 2)

# The Harmony's own Android builds: EGL_image_external needs Android 3.0 SurfaceTexture,
# unknown for the dev kit's builds, so it is left out.
extensions:
  - {name: GL_OES_rgb8_rgba8, source: "[S19] [S22]"}
  - {name: GL_OES_fbo_render_mipmap, source: "[S22]"}
  - {name: GL_NV_depth_nonlinear, source: "[S19] (Tegra 1), Tegra 2 inferred"}
  - {name: GL_OES_EGL_image, source: "[S19] [S22]"}
  - {name: GL_OES_vertex_half_float, source: "[S22]"}
  - {name: GL_NV_coverage_sample, source: "[S19]"}
  - {name: GL_OES_mapbuffer, source: "[S22]"}
  - {name: GL_OES_texture_half_float, source: "[S19] [S22]"}
  - {name: GL_OES_texture_float, source: "[S22] (stored as 16-bit float)"}
  - {name: GL_OES_compressed_ETC1_RGB8_texture, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_compression_latc, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_compression_s3tc, source: "[S19] [S22]"}
  - {name: GL_EXT_texture_filter_anisotropic, source: "[S19] [S2]"}
  - {name: GL_NV_read_buffer, source: "[S19]"}
  - {name: GL_NV_shader_framebuffer_fetch, source: "[S19]"}
  - {name: GL_NV_fbo_color_attachments, source: "[S19]"}
  - {name: GL_EXT_bgra, source: "[S19] [S22]"}

gpu:
  clock_mhz: {value: 333, source: "[S28] (T20, Harmony/Ventana)"}

display:
  # The dev kit drove an LVDS panel or HDMI; which one the paper used is unknown. 1024x600 is the
  # 10-inch panel size of Tegra 2 reference designs of the time.
  width: {value: 1024, source: unverified}
  height: {value: 600, source: unverified}
  refresh_hz: {value: 60, source: unverified}

driver:
  debug_build: {value: true, source: paper}
  debug_factor: {value: 21.25, source: calibrated, fitted_to: "paper: reflection 12 FPS on the Harmony in debug mode, on the recorded reflection frame of the bench scene at 1024x600 without shadows (andar bench devices --fit)"}
