#version 100
// Cube-map construction after Ropinski et al. 2004: one face of the cube map is
// drawn per call into an FBO with that face attached. a_position is the face's
// NDC (see andar_py/render/passes/cube_map.py for the face orientation table);
// a_texcoord = (s q, t q, q) into the camera frame, q = 1 for plain affine
// texturing, q from the quad's diagonals for projective texturing of trapezoids.

attribute vec2 a_position;
attribute vec3 a_texcoord;
varying vec3 v_texcoord;

void main()
{
    v_texcoord = a_texcoord;
    gl_Position = vec4(a_position, 0.0, 1.0);
}
