// Include nesting level 9.
