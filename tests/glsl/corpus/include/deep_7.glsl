// Include nesting level 7.
#include "deep_8.glsl"
