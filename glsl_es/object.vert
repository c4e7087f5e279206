#version 100
// Vertex shader of every object pass (diffuse, reflect, refract back and front).
// Eye space is GL's right-handed one (ARToolKit5 arglCameraViewRH): x right, y up,
// the camera looks down -z. u_modelview / u_projection are uploaded column-major.
// u_normal_matrix = inverse-transpose of the modelview's 3x3.
//
// Lengths handed to the fragment stage are in decimetres, not millimetres: fragment
// shaders run at mediump, which is fp16 on many mobile GPUs (and on Mesa, which lowers
// mediump to 16 bits): |p|^2 of a point 400 mm away would overflow fp16's 65504, while
// in dm it is 16 and still resolves 0.2 mm.
// THICKNESS_DN: a_thickness_n is Wyman's d_N, the distance from the vertex to the
// far side of the mesh along -N (mm, precomputed by ray casting on the CPU).

attribute vec3 a_position;
attribute vec3 a_normal;
#ifdef THICKNESS_DN
attribute float a_thickness_n;
varying float v_thickness_n;   // dm
#endif

uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;

varying vec3 v_eye_position;   // dm
varying vec3 v_eye_normal;

const float FRAGMENT_UNITS_PER_MM = 0.01;   // mm -> dm (andar_py.render.constants)

void main()
{
    vec4 eye = u_modelview * vec4(a_position, 1.0);
    v_eye_position = eye.xyz * FRAGMENT_UNITS_PER_MM;
    v_eye_normal = u_normal_matrix * a_normal;
#ifdef THICKNESS_DN
    v_thickness_n = a_thickness_n * FRAGMENT_UNITS_PER_MM;
#endif
    gl_Position = u_projection * eye;
}
