#version 100
// Section 3.4: "Undefined identifiers not consumed by the defined operator do not default
// to '0'. Use of such identifiers causes an error."
precision mediump float;
#if UNDEFINED_NAME // expect: preprocessor
#endif

void main()
{
    gl_FragColor = vec4(1.0);
}
