"""gesture_execution: named gestures, deictic pointing with IK, bows and nods."""
