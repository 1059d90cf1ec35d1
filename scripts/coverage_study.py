#!/usr/bin/env python3
"""Coverage study of flexid's uncertainty budget (docs/uncertainty.md).

Synthetic experiments whose truth is not the fitted model: the truth is a 32-element beam (flexid
fits 8), its length, diameter, density, tip mass and tip offset drawn from normal distributions with
the stated tolerances, the calibration's scale, origin and angle and the frame rate drawn likewise;
half the tracks come from rendered footage (blur over the exposure, read noise, flicker, Motion JPEG
or H.264 compression) tracked by `flexid track`, half from the simulated marker with AR(1)
(correlated) tracker noise. Every experiment is fitted (`flexid fit`) and identified (`flexid
identify`) from its nominal description; the study counts how often |error| <= 2 sigma_total and the
median sigma_total / |error|: for the fit's E and alpha, and identify's f1, zeta1 and E by each
method. identify's truths: f1 is the truth model's linear first frequency about its gravity
equilibrium (its eigenproblem, reached by a bracketed root find over inversions of clean decays),
zeta1 = alpha / (2 omega_1) (mass-proportional damping). `--truths-only DIR` recomputes f1's truth
and the summary of an existing study folder.

  scripts/coverage_study.py [--flexid build/release/apps/flexid] [--out DIR] [--cases 20] [--jobs 2] [--resume]

Run it on an installed flexid (cmake --install) or a build nobody rebuilds meanwhile: a relinked
binary fails the cases that were running.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import random
import statistics
import subprocess
import sys

NOMINAL = dict(length=0.400, diameter=1.0e-3, density=7850.0, tip_mass=0.020)
TOL = dict(length=1e-3 * 0.400, diameter=2e-3 * 1.0e-3, density=5e-3 * 7850.0, tip_mass=1e-3 * 0.020,
           tip_offset=5e-4, scale=1e-3, origin=1e-4, angle_deg=0.1, frame_rate=5e-5)  # the defaults
MPP = 1.25e-3  # nominal metres per pixel
ORIGIN_PX = (40.0, 40.0)


def experiment_yaml(p, elements, e_pa, alpha, initial, duration):
    return f"""description: coverage study
beam:
  length_m: {p['length']!r}
  cross_section: {{shape: circle, diameter_m: {p['diameter']!r}}}
  density_kg_m3: {p['density']!r}
  youngs_modulus_pa: {e_pa!r}
  elements: {elements}
tip_body:
  mass_kg: {p['tip_mass']!r}
  com_offset_m: [{p['offset_t']!r}, {p['offset_n']!r}]
  inertia_kg_m2: 0.0
gravity_m_s2: 9.81
damping: {{alpha_per_s: {alpha!r}, beta_s: 0.0}}
initial: {initial}
simulation: {{duration_s: {duration!r}, step_s: 1.0e-3, spectral_radius: 0.5}}
"""


def calibration_yaml(mpp, origin, angle_deg):
    return f"origin_px: [{origin[0]!r}, {origin[1]!r}]\nmetres_per_px: {mpp!r}\nx_axis_deg: {angle_deg!r}\n"


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise RuntimeError(" ".join(cmd) + " failed: " + r.stderr.strip())
    return r


def draw_case(i, seed):
    rng = random.Random(seed * 1000 + i)
    truth = {k: rng.gauss(v, TOL[k]) for k, v in NOMINAL.items()}
    truth["offset_t"] = rng.gauss(0.0, TOL["tip_offset"])
    truth["offset_n"] = rng.gauss(0.0, TOL["tip_offset"])
    case = dict(
        index=i,
        kind="rendered" if i % 2 == 0 else "simulated",
        truth=truth,
        e_pa=rng.uniform(1.9e11, 2.1e11),
        alpha=rng.uniform(0.02, 0.3),
        large=rng.random() < 0.5,
        scale=rng.gauss(0.0, TOL["scale"]),
        origin=(rng.gauss(0.0, TOL["origin"]), rng.gauss(0.0, TOL["origin"])),
        angle_deg=rng.gauss(0.0, TOL["angle_deg"]),
        frame_rate=rng.gauss(0.0, TOL["frame_rate"]),
        ar1=rng.uniform(0.5, 0.95),
        noise_m=rng.uniform(5e-5, 3e-4),
        codec=".mp4" if rng.random() < 0.5 else ".avi",
        read_noise=rng.uniform(0.005, 0.02),
        seed=rng.randrange(1 << 30),
    )
    return case


def initial_of(case):
    if case["large"]:
        return "{shape: straight}"
    return "{shape: static_tip_force, tip_force_n: [0.0, 0.02]}"


def track_rendered(case, d, flexid, fps, duration):
    """Footage from the true experiment and the true camera, tracked with the nominal calibration."""
    true_mpp = MPP * (1 + case["scale"])
    o = case["origin"]
    # The world origin sits at the true origin pixel; the nominal calibration states ORIGIN_PX.
    true_origin_px = (ORIGIN_PX[0] - o[0] / MPP, ORIGIN_PX[1] + o[1] / MPP)
    with open(f"{d}/true_cal.yaml", "w") as f:
        f.write(calibration_yaml(true_mpp, true_origin_px, case["angle_deg"]))
    video = f"{d}/footage{case['codec']}"
    true_fps = fps * (1 + case["frame_rate"])
    run([flexid, "synth", f"{d}/truth.yaml", "--calibration", f"{d}/true_cal.yaml", "-o", video, "--fps",
         repr(true_fps), "--width", "400", "--height", "360", "--read-noise", repr(case["read_noise"]),
         "--flicker", "0.01", "--target-diameter-m", "0.020", "--tip-length-m", "0.020", "--tip-height-m", "0.012",
         "--seed", str(case["seed"]), "--duration-s", repr(duration), "-q"])
    run([flexid, "track", video, "--calibration", f"{d}/nominal_cal.yaml", "--fps", repr(fps), "-o",
         f"{d}/track.csv"])


def track_simulated(case, d, flexid, fps, duration):
    """The true marker path with the calibration's and clock's errors and AR(1) tracker noise."""
    run([flexid, "simulate", f"{d}/truth.yaml", "-o", f"{d}/sim.csv"])
    with open(f"{d}/sim.csv") as f:
        rows = list(csv.DictReader(f))
    t_sim = [float(r["t_s"]) for r in rows]
    xs = [float(r["x_m"]) for r in rows]
    ys = [float(r["y_m"]) for r in rows]
    h = t_sim[1] - t_sim[0]
    rng = random.Random(case["seed"])
    rho, s = case["ar1"], case["noise_m"] * math.sqrt(1 - case["ar1"] ** 2)
    ex = rng.gauss(0, case["noise_m"])
    ey = rng.gauss(0, case["noise_m"])
    a = math.radians(case["angle_deg"])
    frames = int(duration * fps)
    with open(f"{d}/track.csv", "w") as f:
        f.write("frame,t_s,u_px,v_px,x_m,y_m,quality\n")
        for k in range(frames):
            t_true = k / (fps * (1 + case["frame_rate"]))
            j = min(int(t_true / h), len(t_sim) - 2)
            w = (t_true - t_sim[j]) / h
            x = xs[j] * (1 - w) + xs[j + 1] * w
            y = ys[j] * (1 - w) + ys[j + 1] * w
            # measured = (1 + scale) R(angle) p + origin error (the calibration's errors)
            xm = (1 + case["scale"]) * (math.cos(a) * x - math.sin(a) * y) + case["origin"][0]
            ym = (1 + case["scale"]) * (math.sin(a) * x + math.cos(a) * y) + case["origin"][1]
            if k:
                ex = rho * ex + rng.gauss(0, s)
                ey = rho * ey + rng.gauss(0, s)
            f.write(f"{k},{k / fps:.9f},,,{xm + ex:.9e},{ym + ey:.9e},1\n")


def identified_modulus(flexid, experiment, f_hz, d):
    """E that `flexid identify --experiment` gives for a clean decay at undamped frequency f_hz:
    the experiment's linearised first eigenfrequency inverted (a 20 s, 200 fps damped cosine with
    zeta 0.001 in the u_px column, identified to ~1e-9 relative; not x_m/y_m, so that identify does
    not simulate the experiment's release for its amplitude shift)."""
    zeta, wn = 0.001, 2 * math.pi * f_hz
    wd = wn * math.sqrt(1 - zeta * zeta)
    with open(f"{d}/clean.csv", "w") as f:
        f.write("frame,t_s,u_px,v_px,x_m,y_m,quality\n")
        for k in range(4000):
            t = k / 200.0
            f.write(f"{k},{t:.9f},{0.005 * math.exp(-zeta * wn * t) * math.cos(wd * t):.12e},,,,1\n")
    run([flexid, "identify", f"{d}/clean.csv", "--signal", "u_px", "--experiment", experiment, "-o", f"{d}/clean.json"])
    with open(f"{d}/clean.json") as f:
        j = json.load(f)
    return j["youngs_modulus_pa"], j["modes"][0]["f_hz"]


def true_first_frequency(flexid, d, e_true, f_start):
    """The truth model's linear f1 (about its gravity equilibrium) at E = e_true: the root of
    ln E(f) - ln e_true, E(f) from inverting clean decays of the truth experiment, bracketed and
    found by the Illinois (regula falsi) method to 1e-7 in ln f. At a large sag f1 depends weakly on
    E (the rod swings like a pendulum), so an unbracketed secant can leave the branch."""
    def g(f):
        return math.log(identified_modulus(flexid, f"{d}/truth.yaml", f, d)[0] / e_true)
    # A narrow bracket about the measured f, widened until it holds a sign change: the root nearest
    # the decay's frequency (a 10 % bracket once took in a jump of E(f) between two roots).
    lo, hi = 0.998 * f_start, 1.002 * f_start
    glo, ghi = g(lo), g(hi)
    while glo > 0:
        lo, glo = lo * 0.99, g(lo * 0.99)
    while ghi < 0:
        hi, ghi = hi * 1.01, g(hi * 1.01)
    side = 0
    for _ in range(60):
        f = (lo * ghi - hi * glo) / (ghi - glo)
        gf = g(f)
        if abs(gf) < 1e-9 or (hi - lo) < 1e-7 * f:
            if abs(gf) > 1e-5:  # the bracket closed on a jump of E(f), not on a root
                raise RuntimeError(f"{d}: f1's truth: E(f) jumps at {f} Hz (ln E / E_true = {gf})")
            return f
        if gf > 0:
            hi, ghi = f, gf
            if side == -1:
                glo *= 0.5
            side = -1
        else:
            lo, glo = f, gf
            if side == 1:
                ghi *= 0.5
            side = 1
    return f


def one_case(case, out, flexid, resume=False):
    d = f"{out}/case{case['index']:02d}"
    os.makedirs(d, exist_ok=True)
    if resume and os.path.exists(f"{d}/row.json"):
        with open(f"{d}/row.json") as f:
            return json.load(f)
    row = fitted_case(case, d, flexid, resume)
    with open(f"{d}/row.json", "w") as f:
        json.dump(row, f)
    return row


def fitted_case(case, d, flexid, resume):
    """The case's track, fit and identification (kept from an interrupted study with resume), and the
    row of its results against the truths."""
    duration, fps = (6.0, 100.0) if case["kind"] == "rendered" else (6.0, 200.0)
    nominal = dict(NOMINAL, offset_t=0.0, offset_n=0.0)
    with open(f"{d}/truth.yaml", "w") as f:
        f.write(experiment_yaml(case["truth"], 32, case["e_pa"], case["alpha"], initial_of(case), duration + 0.1))
    with open(f"{d}/nominal.yaml", "w") as f:
        f.write(experiment_yaml(nominal, 8, 1.9e11, 0.0, initial_of(case), duration))
    with open(f"{d}/nominal_cal.yaml", "w") as f:
        f.write(calibration_yaml(MPP, ORIGIN_PX, 0.0))
    done = resume and all(os.path.exists(f"{d}/{n}") for n in ("track.csv", "fit.json", "fit.exit", "id.json", "id.exit"))
    if not done:
        (track_rendered if case["kind"] == "rendered" else track_simulated)(case, d, flexid, fps, duration)
        fit = run([flexid, "fit", f"{d}/nominal.yaml", f"{d}/track.csv", "-o", f"{d}/fit.json"])
        with open(f"{d}/fit.exit", "w") as f:
            f.write(str(fit.returncode))
        try:
            ident = run([flexid, "identify", f"{d}/track.csv", "--experiment", f"{d}/nominal.yaml", "-o", f"{d}/id.json"])
            identify_exit = ident.returncode
        except RuntimeError as e:  # counted, not hidden: the summary reports identify's failures
            print(f"case {case['index']}: {e}", file=sys.stderr)
            identify_exit = 2
        with open(f"{d}/id.exit", "w") as f:
            f.write(str(identify_exit))
    with open(f"{d}/fit.exit") as f:
        fit_exit = int(f.read())
    with open(f"{d}/id.exit") as f:
        identify_exit = int(f.read())
    ij = {}
    if identify_exit != 2:
        with open(f"{d}/id.json") as f:
            ij = json.load(f)
    with open(f"{d}/fit.json") as f:
        fj = json.load(f)
    row = dict(case=case["index"], kind=case["kind"], codec=case["codec"] if case["kind"] == "rendered" else "",
               e_true=case["e_pa"], alpha_true=case["alpha"], e_fit=fj["youngs_modulus_pa"],
               e_std=fj["youngs_modulus_std_pa"], alpha_fit=fj["alpha_per_s"], alpha_std=fj["alpha_std_per_s"],
               e_white=fj["uncertainty"]["youngs_modulus_pa"]["white_noise_std"],
               alpha_white=fj["uncertainty"]["alpha_per_s"]["white_noise_std"], exit_fit=fit_exit,
               exit_identify=identify_exit)
    for e in ij.get("youngs_modulus_estimates", []):
        row[f"id_{e['method']}"] = e["youngs_modulus_pa"]
        row[f"id_{e['method']}_std"] = e["std_pa"]
    if ij.get("modes"):
        m = ij["modes"][0]
        f_true = true_first_frequency(flexid, d, case["e_pa"], m["f_hz"])
        row.update(f1_true=f_true, f1=m["f_hz"], f1_std=m["f_std_hz"], zeta1=m["zeta"], zeta1_std=m["zeta_std"],
                   # mass-proportional damping: zeta = alpha / (2 omega_1) exactly for the linear mode
                   zeta1_true=case["alpha"] / (4 * math.pi * f_true),
                   f1_white=ij["uncertainty"]["modes[0].f_hz"]["white_noise_std"],
                   zeta1_white=ij["uncertainty"]["modes[0].zeta"]["white_noise_std"])
    return row


def summarise(rows, key, truth, std):
    z = [abs(r[key] - r[truth]) / r[std] for r in rows if r.get(std)]
    ratio = [r[std] / abs(r[key] - r[truth]) for r in rows if r.get(std) and r[key] != r[truth]]
    return dict(n=len(z), within_2_sigma=sum(v <= 2 for v in z) / len(z), median_sigma_over_error=statistics.median(ratio),
                median_abs_z=statistics.median(z))


def read_rows(out):
    """coverage.csv of a study folder, numbers as numbers and empty cells left out."""
    rows = []
    with open(f"{out}/coverage.csv") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                if v == "":
                    continue
                try:
                    row[k] = int(v) if k in ("case", "exit_fit", "exit_identify") else float(v)
                except ValueError:
                    row[k] = v
            rows.append(row)
    return rows


def retruth(rows, out, flexid, jobs):
    """f1's and zeta1's truths again, for a study folder made before the bracketed root find."""
    def one(r):
        if "f1" in r:
            d = f"{out}/case{r['case']:02d}"
            r["f1_true"] = true_first_frequency(flexid, d, r["e_true"], r["f1"])
            r["zeta1_true"] = r["alpha_true"] / (4 * math.pi * r["f1_true"])
        return r
    with concurrent.futures.ThreadPoolExecutor(jobs) as pool:
        return list(pool.map(one, rows))


def report(rows, out):
    """Writes coverage.csv and summary.json, prints the table; 0 when every judged estimate meets
    the aim (>= 90 % within 2 sigma, median sigma/|error| <= 5)."""
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k not in rows[0], k))
    with open(f"{out}/coverage.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    summary = {"fit_youngs_modulus": summarise(rows, "e_fit", "e_true", "e_std"),
               "fit_alpha": summarise(rows, "alpha_fit", "alpha_true", "alpha_std"),
               "fit_youngs_modulus_white_noise_only": summarise(rows, "e_fit", "e_true", "e_white"),
               "fit_alpha_white_noise_only": summarise(rows, "alpha_fit", "alpha_true", "alpha_white")}
    have = [r for r in rows if "f1" in r]
    summary["identify_f1"] = summarise(have, "f1", "f1_true", "f1_std")
    summary["identify_zeta1"] = summarise(have, "zeta1", "zeta1_true", "zeta1_std")
    summary["identify_f1_white_noise_only"] = summarise(have, "f1", "f1_true", "f1_white")
    summary["identify_zeta1_white_noise_only"] = summarise(have, "zeta1", "zeta1_true", "zeta1_white")
    methods = sorted({k[3:] for r in rows for k in r if k.startswith("id_") and not k.endswith("_std")})
    for m in methods:
        have = [r for r in rows if f"id_{m}" in r]
        summary[f"identify_{m}"] = summarise(have, f"id_{m}", "e_true", f"id_{m}_std")
    summary["identify_failures"] = sum(r["exit_identify"] == 2 for r in rows)
    summary["fit_untrusted"] = sum(r["exit_fit"] == 3 for r in rows)
    with open(f"{out}/summary.json", "w") as f:
        json.dump(summary, f, indent=2)
    for k, v in summary.items():
        if not isinstance(v, dict):
            print(f"{k}: {v}")
            continue
        print(f"{k:45s} n {v['n']:3d}  |err| <= 2 sigma: {100 * v['within_2_sigma']:5.1f} %   "
              f"median sigma/|err| {v['median_sigma_over_error']:8.2f}")
    judged = ["fit_youngs_modulus", "fit_alpha", "identify_f1", "identify_zeta1"] + [f"identify_{m}" for m in methods]
    ok = all(summary[k]["within_2_sigma"] >= 0.9 and summary[k]["median_sigma_over_error"] <= 5 for k in judged)
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--flexid", default="build/release/apps/flexid")
    ap.add_argument("--out", default="coverage-study")
    ap.add_argument("--cases", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--resume", action="store_true",
                    help="keep the cases of --out that an earlier run finished (their row.json) or fitted")
    ap.add_argument("--truths-only", action="store_true",
                    help="recompute identify's f1 and zeta1 truths of the study in --out, and its summary")
    a = ap.parse_args()
    flexid = os.path.abspath(a.flexid)
    if a.truths_only:
        return report(retruth(read_rows(a.out), a.out, flexid, a.jobs), a.out)
    os.makedirs(a.out, exist_ok=True)
    cases = [draw_case(i, a.seed) for i in range(a.cases)]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda c: one_case(c, a.out, flexid, a.resume), cases))
    return report(rows, a.out)


if __name__ == "__main__":
    sys.exit(main())
