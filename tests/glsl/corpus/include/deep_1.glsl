// Include nesting level 1.
#include "deep_2.glsl"
