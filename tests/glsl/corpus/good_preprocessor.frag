#version 100
// good-for: preprocessor
// Section 3.4: object- and function-like macros, defined, #elif, the null directive, #line,
// and undefined names in the unevaluated operand of || (not an error).
#
#define TWICE(x) ((x) * 2.0)
#define HALF 0.5
#if defined(HALF) && !defined UNDEFINED_NAME
#define VALUE TWICE(HALF)
#elif 1 || ANOTHER_UNDEFINED_NAME
#define VALUE 0.0
#endif
#line 100
precision mediump float;

void main()
{
    gl_FragColor = vec4(VALUE, float(__LINE__ - 103), 0.0, 1.0);
}
