// Include nesting level 4.
#include "deep_5.glsl"
