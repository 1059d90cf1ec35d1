# A camera square to the beam's plane, 1.25 mm per pixel
origin_px: [40.0, 40.0]
metres_per_px: 1.25e-3
x_axis_deg: 0.0
