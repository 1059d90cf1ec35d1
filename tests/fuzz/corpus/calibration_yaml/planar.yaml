# A camera square to the beam's plane, 0.6 mm per pixel
origin_px: [30.0, 40.0]
metres_per_px: 6.0e-4
x_axis_deg: 0.0
