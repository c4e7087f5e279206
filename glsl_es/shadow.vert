#version 100
// Contact shadow: a soft dark ellipse on the marker plane under an object, so virtual
// objects sit on the table instead of floating over the camera image. a_position is
// the unit square [-1, 1]^2; u_mvp maps it onto the object's footprint on the marker
// plane (z = 0) and on to clip space (column-major upload).

attribute vec2 a_position;
uniform mat4 u_mvp;
varying vec2 v_local;

void main()
{
    v_local = a_position;
    gl_Position = u_mvp * vec4(a_position, 0.0, 1.0);
}
