# Six-parameter affine state of a tracked target (paper §II; sht::AffineState). The warp maps the
# canonical template (side template_size, centred at 0) into the image:
# A = scale·R(rotation)·R(−skew)·diag(1, aspect)·R(skew), translation (cx, cy).
float64 cx        # centre x, pixels (0-based image coordinates)
float64 cy        # centre y, pixels
float64 rotation  # θ, radians
float64 scale     # s = box width / template_size
float64 aspect    # a = box height / box width
float64 skew      # φ, radians
