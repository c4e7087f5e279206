// Include nesting level 8.
#include "deep_9.glsl"
