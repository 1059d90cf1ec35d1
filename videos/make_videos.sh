#!/bin/sh
# Regenerates the sample footage in videos/ byte for byte with `flexid synth` (Motion JPEG .avi, seeded
# noise), and each clip's truth.csv (the exposure-averaged target centre per frame).
#   videos/make_videos.sh [path/to/flexid [SAMPLE ...]]   (default: build/release/apps/flexid, every sample)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
flexid=${1:-"$here/../build/release/apps/flexid"}
[ -x "$flexid" ] || { echo "make_videos.sh: no flexid at $flexid (build it first)" >&2; exit 2; }
[ $# -gt 0 ] && shift
only="$*"
wanted() {  # sample name: made when no SAMPLE was named, or it was
  [ -z "$only" ] || case " $only " in *" $1 "*) true ;; *) false ;; esac
}

synth() {  # name, then synth options
  name=$1; shift
  wanted "$name" || return 0
  "$flexid" synth "$here/$name/truth.yaml" --calibration "$here/$name/calibration.yaml" \
    -o "$here/$name/$name.avi" --truth "$here/$name/truth.csv" --seed 2026 "$@"
}

# The paper's large release: 1 mm x 400 mm wire, 20 g tip mass, released straight; 10 s at 100 fps.
synth large_release --fps 100 --width 400 --height 360 --read-noise 0.006 --flicker 0.01 \
  --target-diameter-m 0.020 --tip-length-m 0.020 --tip-height-m 0.012
# A small-amplitude release of the bare wire with a 1 g target (E and zeta): 5 s at 200 fps.
synth small_release --fps 200 --width 760 --height 200 --read-noise 0.006 \
  --target-diameter-m 0.010 --tip-length-m 0.006 --tip-height-m 0.006
# An impact on the same wire: two modes; 4 s at 250 fps.
synth impact --fps 250 --width 760 --height 200 --read-noise 0.006 \
  --target-diameter-m 0.010 --tip-length-m 0.006 --tip-height-m 0.006
# The paper's plate (400 x 204 x 0.4 mm, 400 g) through one perspective camera 1 m away, 35 degrees to
# the side: 5 s at 100 fps.
synth plate --fps 100 --read-noise 0.006 --target-diameter-m 0.020 --tip-length-m 0.030 --tip-height-m 0.020 \
  --tip-depth-m 0.030
# The same plate filmed by two cameras (plate_stereo/calibration.yaml, from scripts/plate_stereo_cameras.py:
# 1 m from the tip region, 25 degrees to -x and 15 degrees to +x of the plate's z axis, each its own lens):
# left.avi is camera 1's view, right.avi camera 2's, frame-synchronous; 5 s at 100 fps.
! wanted plate_stereo || "$flexid" synth "$here/plate_stereo/truth.yaml" --calibration "$here/plate_stereo/calibration.yaml" \
  -o "$here/plate_stereo/left.avi" "$here/plate_stereo/right.avi" --truth "$here/plate_stereo/truth.csv" --seed 2026 \
  --fps 100 --read-noise 0.006 --target-diameter-m 0.020 --tip-length-m 0.030 --tip-height-m 0.020 --tip-depth-m 0.030
