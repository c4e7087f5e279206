# Every program the renderer builds, and every #define set it builds it with.
# Read by andar_py.render (to build programs), andar validate (to check each variant on each
# device profile) and the Android asset bundle. A variant with `requires` applies only on
# profiles that have all the listed extensions.
programs:
  background:  # camera frame -> screen
    vertex: background.vert
    fragment: background.frag
    variants:
      - defines: {}
      - defines: {CAMERA_YUV: 1}
      - defines: {CAMERA_YUV: 1, CHROMA_VU: 1}
  cube_map:  # camera frame -> one cube-map face (Ropinski)
    vertex: cube_map.vert
    fragment: cube_map.frag
    variants:
      - defines: {}
      - defines: {CAMERA_YUV: 1}
      - defines: {CAMERA_YUV: 1, CHROMA_VU: 1}
  diffuse:  # Lambert shading
    vertex: object.vert
    fragment: diffuse.frag
    variants:
      - defines: {}
  shadow:  # soft contact shadow under an object (render option shadows: true)
    vertex: shadow.vert
    fragment: shadow.frag
    variants:
      - defines: {}
  reflection:  # cube-map reflection
    vertex: object.vert
    fragment: reflection.frag
    variants:
      - defines: {}
      - defines: {FRESNEL: 1}
  refraction_back:  # Wyman pass 1: back normals / packed depth
    vertex: object.vert
    fragment: refraction_back.frag
    variants:
      - defines: {}
      - defines: {DEPTH_PACKED: 1}
  refraction:  # Wyman pass 2: two-interface refraction
    vertex: object.vert
    fragment: refraction.frag
    variants:
      - defines: {DEPTH_TEXTURE: 1}
        requires: [GL_OES_depth_texture]
      - defines: {DEPTH_TEXTURE: 1, THICKNESS_DN: 1}
        requires: [GL_OES_depth_texture]
      - defines: {DEPTH_TEXTURE: 1, FRESNEL: 1}
        requires: [GL_OES_depth_texture]
      - defines: {DEPTH_TEXTURE: 1, FRESNEL: 1, THICKNESS_DN: 1}
        requires: [GL_OES_depth_texture]
      - defines: {DEPTH_PACKED: 1}
      - defines: {DEPTH_PACKED: 1, THICKNESS_DN: 1}
      - defines: {DEPTH_PACKED: 1, FRESNEL: 1}
      - defines: {DEPTH_PACKED: 1, FRESNEL: 1, THICKNESS_DN: 1}
