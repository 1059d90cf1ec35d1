#!/usr/bin/python3
"""The stereo pair of the bundled stereo plate sample (videos/plate_stereo/calibration.yaml).

Two perspective cameras 1.0 m from a point beside the plate's tip region, each looking at it, on the
plate's +z side (the target disk faces +z): camera 1 ("left") 25 degrees towards -x of the plate's z
axis, camera 2 ("right") 15 degrees towards +x, both 12 degrees above; a baseline of 0.67 m.
Each camera has its own focal length and a little radial distortion, so that the synth renders, and
the tracker undoes, two different lenses. Prints the calibration.yaml (interface.md's cameras: form,
X_c = R X_w + t) to stdout:
    scripts/plate_stereo_cameras.py > videos/plate_stereo/calibration.yaml
The same pair looking at another point from another distance (the stereo beam test's cameras):
    scripts/plate_stereo_cameras.py --look-at 0.25,-0.03,0 --distance 0.8 > tests/data/stereo_beam/calibration.yaml
"""
import argparse
import math

LOOK_AT = (0.24, -0.22, 0.06)  # [m], between the clamp and the marker corner (0.29, -0.25, 0.10)
DISTANCE_M = 1.0
ELEVATION_DEG = 12.0
CAMERAS = [  # name, azimuth from +z towards +x [deg], focal length [px], dist_coeffs
    ("left", -25.0, 1250.0, [-0.04, 0.02, 0.0, 0.0, 0.0]),
    ("right", 15.0, 1300.0, [0.03, -0.01, 0.0, 0.0, 0.0]),
]
SIZE = (640, 480)


def sub(a, b): return [a[i] - b[i] for i in range(3)]
def dot(a, b): return sum(a[i] * b[i] for i in range(3))
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def unit(a):
    n = math.sqrt(dot(a, a))
    return [x / n for x in a]


def camera(azimuth_deg, focal_px):
    az, el = math.radians(azimuth_deg), math.radians(ELEVATION_DEG)
    direction = [math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az)]  # look-at -> centre
    centre = [LOOK_AT[i] + DISTANCE_M * direction[i] for i in range(3)]
    z = unit(sub(LOOK_AT, centre))            # the optical axis
    down = [0.0, -1.0, 0.0]                   # image v along world -y
    y = unit(sub(down, [dot(down, z) * c for c in z]))
    x = cross(y, z)
    R = [x, y, z]
    t = [-dot(R[i], centre) for i in range(3)]
    return R, t, centre


def main():
    global LOOK_AT, DISTANCE_M
    p = argparse.ArgumentParser(description="the stereo pair's calibration.yaml on stdout")
    p.add_argument("--look-at", default=",".join(repr(v) for v in LOOK_AT), help="X,Y,Z [m] both cameras look at")
    p.add_argument("--distance", type=float, default=DISTANCE_M, help="each camera's distance from it [m]")
    a = p.parse_args()
    LOOK_AT, DISTANCE_M = tuple(float(v) for v in a.look_at.split(",")), a.distance
    print("# A stereo pair (scripts/plate_stereo_cameras.py): %g m from (%g, %g, %g) m," % ((DISTANCE_M,) + LOOK_AT))
    print("# camera 1 25 degrees to -x of the world z axis, camera 2 15 degrees to +x, both 12 degrees above;")
    print("# each with its own focal length and radial distortion. interface.md's cameras: form, X_c = R X_w + t.")
    print("cameras:")
    centres = []
    for name, az, f, dist in CAMERAS:
        R, t, c = camera(az, f)
        centres.append(c)
        fmt = lambda v: "[" + ", ".join("%.12f" % (x + 0.0 if abs(x) > 5e-13 else 0.0) for x in v) + "]"
        print("  - name: %s" % name)
        print("    image_size_px: [%d, %d]" % SIZE)
        print("    camera_matrix: [[%.1f, 0.0, %.1f], [0.0, %.1f, %.1f], [0.0, 0.0, 1.0]]" % (f, SIZE[0] / 2, f, SIZE[1] / 2))
        print("    dist_coeffs: [%s]" % ", ".join(repr(d) for d in dist))
        print("    rotation: [%s]" % ", ".join(fmt(r) for r in R))
        print("    translation_m: %s" % fmt(t))
    b = math.sqrt(dot(sub(centres[0], centres[1]), sub(centres[0], centres[1])))
    print("# baseline %.4f m" % b)


if __name__ == "__main__":
    main()
