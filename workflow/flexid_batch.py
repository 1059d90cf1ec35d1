"""flexid batch: finding the experiments under DIR and running one of them (Python standard library only).

Used by the Snakefile beside it (discover, inputs) and run by its per-experiment rule:
    python3 flexid_batch.py run --flexid EXE --experiment-dir DIR/NAME --out OUT/NAME --status STATUS
which runs `flexid run` and always writes STATUS (JSON: exit code, status, the one-line message), so a
failed experiment never stops the others and its error reaches summary.csv.
"""

import argparse
import json
import os
import subprocess
import sys
import time

STATUS_FILE = "batch_status.json"
LOG_FILE = "run.log"
VIDEO_EXTENSIONS = (".avi", ".mp4", ".mkv", ".mov", ".m4v", ".webm", ".mpg", ".mpeg", ".wmv", ".cih", ".cihx")
IMAGE_FOLDER = "frames"
EXPERIMENT, CALIBRATION, FPS = "experiment.yaml", "calibration.yaml", "fps"
TARGET_DIAMETER = "target_diameter_m"  # stereo: one number, passed to run as --target-diameter-m


def experiment_names(root, out=None):
    """The experiment folders of DIR: every folder in it not starting with '.' (OUT excluded), sorted."""
    names = []
    out_real = os.path.realpath(out) if out else None
    for entry in sorted(os.listdir(root)):
        path = os.path.join(root, entry)
        if entry.startswith(".") or not os.path.isdir(path):
            continue
        if out_real and os.path.realpath(path) == out_real:
            continue
        names.append(entry)
    return names


def _stereo(files):
    """(left, right) lists of the entries named left.* and right.* (videos or image folders)."""
    left = [f for f in files if os.path.splitext(f)[0] == "left"]
    right = [f for f in files if os.path.splitext(f)[0] == "right"]
    return left, right


def _stereo_footage(folder, left, right):
    """([camera 1's, camera 2's] paths, problem) of a stereo folder."""
    if len(left) != 1 or len(right) != 1:
        return None, "stereo footage needs one left.* and one right.*, not %s" % ", ".join(left + right)
    return [os.path.join(folder, left[0]), os.path.join(folder, right[0])], None


def find_footage(folder):
    """(footage paths, problem): the footage of one experiment folder (one path, or camera 1's and
    camera 2's for a stereo pair left.*, right.*), or why there is none usable."""
    entries = sorted(os.listdir(folder))
    left, right = _stereo(entries)
    if left and right:
        return _stereo_footage(folder, left, right)
    candidates = []
    if os.path.isdir(os.path.join(folder, IMAGE_FOLDER)):
        candidates.append(IMAGE_FOLDER + "/")
    for e in entries:
        if os.path.isfile(os.path.join(folder, e)) and os.path.splitext(e)[1].lower() in VIDEO_EXTENSIONS:
            candidates.append(e)
    # A Photron .cih (or .cihx) with its .mraw beside it is one recording; a lone .mraw is found by its .cih.
    if not candidates:
        mraw = [e for e in entries if e.lower().endswith(".mraw")]
        if mraw:
            return None, "%s has no .cih beside it" % mraw[0]
        return None, ("no footage (a video file %s, or an image folder %s/)"
                      % ("/".join(VIDEO_EXTENSIONS), IMAGE_FOLDER))
    if len(candidates) > 1:
        return None, "more than one footage: %s (keep one)" % ", ".join(candidates)
    return [os.path.join(folder, candidates[0].rstrip("/"))], None


def inputs(folder):
    """The files a run of this experiment depends on (those that exist): Snakemake reruns it when one
    of them is new or newer than its status file."""
    files = []
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        path = os.path.join(folder, name)
        if name in (EXPERIMENT, CALIBRATION, FPS, TARGET_DIAMETER):
            files.append(path)
        elif name == IMAGE_FOLDER and os.path.isdir(path):
            files.append(path)
        elif os.path.isfile(path) and os.path.splitext(name)[1].lower() in VIDEO_EXTENSIONS + (".mraw",):
            files.append(path)
        elif os.path.splitext(name)[0] in ("left", "right"):
            files.append(path)
    return files


def read_fps(path):
    """The number in an experiment's `fps` (or `target_diameter_m`) file, as text; raises ValueError
    when it is not a positive one."""
    with open(path, encoding="utf-8") as f:
        text = f.read().strip()
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not value > 0 or value == float("inf"):
        raise ValueError("not a positive number: %r" % text)
    return text


def prepare(folder):
    """(flexid run's arguments after `run`, problem): what to run for one folder, or why it cannot be."""
    if not os.path.isdir(folder):
        return None, "no such folder"
    footage, problem = find_footage(folder)
    if problem:
        return None, problem
    for needed in (EXPERIMENT, CALIBRATION):
        if not os.path.isfile(os.path.join(folder, needed)):
            return None, "no %s in the folder" % needed
    args = footage + ["--experiment", os.path.join(folder, EXPERIMENT),
                      "--calibration", os.path.join(folder, CALIBRATION)]
    options = [(FPS, "--fps")] + ([(TARGET_DIAMETER, "--target-diameter-m")] if len(footage) == 2 else [])
    for name, option in options:
        path = os.path.join(folder, name)
        if os.path.isfile(path):
            try:
                args += [option, read_fps(path)]
            except ValueError as e:
                return None, "%s: %s" % (path, e)
    return args, None


def one_line_message(stderr_text):
    """flexid's one-line reason: its last `error:` or `untrusted result:` line, without the prefix."""
    lines = [l.strip() for l in stderr_text.splitlines() if l.strip()]
    for marker in (": error: ", ": untrusted result: "):
        for line in reversed(lines):
            if marker in line:
                return line.split(marker, 1)[1]
    return lines[-1] if lines else ""


def status_of(code):
    return {0: "ok", 3: "untrusted"}.get(code, "failed")


def write_json_atomically(path, value):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(value, f, indent=1)
        f.write("\n")
    os.replace(tmp, path)


def run_one(flexid, folder, out, status_path):
    """Runs `flexid run` on one experiment folder into out; writes status_path whatever happens."""
    os.makedirs(out, exist_ok=True)
    name = os.path.basename(os.path.normpath(folder))
    record = {"name": name, "folder": os.path.abspath(folder), "exit_code": None, "status": "failed",
              "message": "", "command": [], "seconds": 0.0}
    args, problem = prepare(folder)
    if problem:
        record["message"] = problem
        # The files of an earlier, successful run of this folder would contradict the status.
        for stale in ("track.csv", "identify.json", "fit.json", "trace.csv", "report.html"):
            if os.path.exists(os.path.join(out, stale)):
                os.remove(os.path.join(out, stale))
        write_json_atomically(status_path, record)
        return
    command = [flexid, "run"] + args + ["--out", out]
    record["command"] = command
    t0 = time.monotonic()
    try:
        done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, check=False)
        err = done.stderr.decode("utf-8", errors="replace")
        code = done.returncode
    except OSError as e:
        err, code = "flexid batch: error: cannot start %s: %s" % (flexid, e.strerror), 2
    record["seconds"] = round(time.monotonic() - t0, 3)
    with open(os.path.join(out, LOG_FILE), "w", encoding="utf-8") as f:
        f.write(err)
    record["exit_code"] = code
    record["status"] = status_of(code)
    message = one_line_message(err) if code != 0 else ""
    if code < 0:
        message = "flexid run was killed by signal %d%s" % (-code, (": " + message) if message else "")
    elif code not in (0, 2, 3):
        message = "flexid run ended with exit code %d%s" % (code, (": " + message) if message else "")
    record["message"] = message
    write_json_atomically(status_path, record)


def main(argv):
    parser = argparse.ArgumentParser(prog="flexid_batch.py")
    sub = parser.add_subparsers(dest="verb", required=True)
    run = sub.add_parser("run", help="run one experiment folder, always writing its status file")
    run.add_argument("--flexid", required=True)
    run.add_argument("--experiment-dir", required=True)
    run.add_argument("--out", required=True)
    run.add_argument("--status", required=True)
    a = parser.parse_args(argv)
    run_one(a.flexid, a.experiment_dir, a.out, a.status)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
