// Include nesting level 6.
#include "deep_7.glsl"
