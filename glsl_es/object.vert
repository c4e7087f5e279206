#version 100
// Vertex shader of every object pass (diffuse, reflect, refract back and front).
// Eye space is GL's right-handed one (ARToolKit5 arglCameraViewRH): x right, y up,
// the camera looks down -z. u_modelview / u_projection are uploaded column-major.
// u_normal_matrix = inverse-transpose of the modelview's 3x3.
// THICKNESS_DN: a_thickness_n is Wyman's d_N, the distance from the vertex to the
// far side of the mesh along -N (mm, precomputed by ray casting on the CPU).

attribute vec3 a_position;
attribute vec3 a_normal;
#ifdef THICKNESS_DN
attribute float a_thickness_n;
varying float v_thickness_n;
#endif

uniform mat4 u_modelview;
uniform mat4 u_projection;
uniform mat3 u_normal_matrix;

varying vec3 v_eye_position;
varying vec3 v_eye_normal;

void main()
{
    vec4 eye = u_modelview * vec4(a_position, 1.0);
    v_eye_position = eye.xyz;
    v_eye_normal = u_normal_matrix * a_normal;
#ifdef THICKNESS_DN
    v_thickness_n = a_thickness_n;
#endif
    gl_Position = u_projection * eye;
}
