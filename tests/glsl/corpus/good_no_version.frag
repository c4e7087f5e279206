// pair: good_no_version.vert
// good-for: version
// GLSL ES 1.00 section 3.4: "compilation units that do not include a #version directive
// will be treated as targeting version 100" -- most Android apps' shaders look like this.
precision mediump float;
varying vec2 v_uv;
uniform sampler2D u_image;

void main()
{
    gl_FragColor = texture2D(u_image, v_uv);
}
