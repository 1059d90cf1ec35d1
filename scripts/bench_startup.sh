#!/bin/sh
# Whole-process start-up of the flexid binary: the median wall time of N runs (default 10) of
#   a bare C++ program (an empty main, compiled here with the system's c++),
#   flexid --help,
#   flexid simulate of a 0.01 s experiment (the bundled small-release beam, 10 steps),
#   flexid track of a small video (20 frames 160 x 120, rendered here by flexid synth): the one verb
#   here that loads the footage module (OpenCV's videoio and imgcodecs).
# Usage: scripts/bench_startup.sh [path/to/flexid] [runs]     (default build/release/apps/flexid)
set -eu

here=$(cd "$(dirname "$0")/.." && pwd)
flexid=${1:-$here/build/release/apps/flexid}
runs=${2:-10}
[ -x "$flexid" ] || { echo "bench_startup.sh: no flexid binary at $flexid" >&2; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

printf 'int main() { return 0; }\n' > "$work/bare.cc"
c++ -O2 -o "$work/bare" "$work/bare.cc"
sed 's/duration_s: 5.0/duration_s: 0.01/' "$here/videos/small_release/experiment.yaml" > "$work/exp.yaml"
printf 'origin_px: [20.0, 60.0]\nmetres_per_px: 4.0e-3\nx_axis_deg: 0.0\n' > "$work/cal.yaml"
"$flexid" synth "$here/videos/small_release/experiment.yaml" --calibration "$work/cal.yaml" -o "$work/clip.avi" \
  --fps 200 --duration-s 0.1 --width 160 --height 120 --quiet 2>/dev/null

# median_ms LABEL COMMAND...: runs COMMAND `runs` times, prints the median wall time in ms.
median_ms() {
  label=$1
  shift
  : > "$work/times"
  i=0
  while [ "$i" -lt "$runs" ]; do
    t0=$(date +%s%N)
    "$@" > /dev/null 2>&1 || { echo "bench_startup.sh: failed: $*" >&2; exit 1; }
    t1=$(date +%s%N)
    echo $(( (t1 - t0) / 1000 )) >> "$work/times"
    i=$((i + 1))
  done
  sort -n "$work/times" | awk -v label="$label" -v n="$runs" '
    { t[NR] = $1 }
    END {
      m = (n % 2) ? t[(n + 1) / 2] : (t[n / 2] + t[n / 2 + 1]) / 2
      printf "%-36s median %7.1f ms   (min %.1f, max %.1f; %d runs)\n", label, m / 1000, t[1] / 1000, t[n] / 1000, n
    }'
}

echo "$(uname -m), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), $(date +%F)"
echo "binary: $flexid ($(ldd "$flexid" | wc -l) shared libraries)"
median_ms "bare C++ program" "$work/bare"
median_ms "flexid --help" "$flexid" --help
median_ms "flexid simulate (0.01 s, 10 steps)" "$flexid" simulate "$work/exp.yaml" -o "$work/sim.csv"
median_ms "flexid track (20 frames 160x120)" "$flexid" track "$work/clip.avi" -o "$work/track.csv"
