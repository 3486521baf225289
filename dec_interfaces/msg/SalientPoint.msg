# One peak of a saliency map.
float32 x                       # column in pixels of the full-size image
float32 y                       # row in pixels of the full-size image
float32 score                   # normalised saliency, 0..1
float32 depth                   # depth at the peak in metres (NaN if unknown)
