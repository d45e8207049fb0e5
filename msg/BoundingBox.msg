# Axis-aligned box in pixels, 0-based top-left corner, sub-pixel (not clipped to the image).
float64 x
float64 y
float64 width
float64 height
