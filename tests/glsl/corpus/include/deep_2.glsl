// Include nesting level 2.
#include "deep_3.glsl"
