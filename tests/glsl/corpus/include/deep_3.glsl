// Include nesting level 3.
#include "deep_4.glsl"
