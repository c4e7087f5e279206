// Include nesting level 5.
#include "deep_6.glsl"
