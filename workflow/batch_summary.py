"""flexid batch: OUT/summary.csv and OUT/summary.html from every experiment's status file and its run
folder's fit.json and identify.json (Python standard library only).

    python3 batch_summary.py --csv OUT/summary.csv --html OUT/summary.html STATUS...
"""

import argparse
import csv
import html
import io
import json
import math
import os
import sys

COLUMNS = ["name", "status", "youngs_modulus_pa", "youngs_modulus_std_pa", "alpha_per_s", "alpha_std_per_s",
           "f1_hz", "zeta1", "rms_residual_m", "message"]
NUMBERS = COLUMNS[2:9]


def _load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _number(value):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return None
    return float(value)


def first_mode(identify):
    """identify.json's first mode that is not a possible harmonic (modes are sorted by frequency)."""
    for mode in (identify or {}).get("modes") or []:
        if not mode.get("possible_harmonic", False):
            return mode
    return {}


def row_of(status_path):
    """One summary row (numbers as floats or None) from a status file and the run folder beside it."""
    status = _load(status_path) or {}
    folder = os.path.dirname(status_path)
    row = {c: None for c in COLUMNS}
    row["name"] = status.get("name") or os.path.basename(folder)
    row["status"] = status.get("status", "failed")
    row["message"] = status.get("message", "") if status else "no status file: the experiment did not run"
    if row["status"] == "failed":
        return row
    fit = _load(os.path.join(folder, "fit.json")) or {}
    for key in ("youngs_modulus_pa", "youngs_modulus_std_pa", "alpha_per_s", "alpha_std_per_s", "rms_residual_m"):
        row[key] = _number(fit.get(key))
    mode = first_mode(_load(os.path.join(folder, "identify.json")))
    row["f1_hz"] = _number(mode.get("f_hz"))
    row["zeta1"] = _number(mode.get("zeta"))
    return row


def csv_text(rows):
    """RFC 4180 CSV (a message with a comma or a quote is quoted); numbers in Python's shortest
    round-trip form (repr), an undetermined number empty."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(COLUMNS)
    for r in rows:
        w.writerow([("" if r[c] is None else repr(r[c])) if c in NUMBERS else r[c] for c in COLUMNS])
    return out.getvalue()


def _fmt(v, digits=4):
    return "" if v is None else "%.*g" % (digits, v)


def _bars_svg(rows, key, std_key, scale, label, unit):
    """One horizontal dot-and-bar chart: the value of key per experiment with +-1 std of std_key."""
    pts = [(r["name"], r[key] * scale, (r[std_key] or 0.0) * scale) for r in rows if r[key] is not None]
    row_h, left, width, top = 24, 160, 420, 28
    height = top + row_h * max(len(pts), 1) + 30
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" role="img">' % (left + width + 20, height),
             '<text x="%d" y="16" font-size="13" font-weight="bold">%s [%s] (bars: &#177;1 std)</text>'
             % (left, html.escape(label), html.escape(unit))]
    if not pts:
        parts.append('<text x="%d" y="%d" font-size="12">no value</text></svg>' % (left, top + 14))
        return "".join(parts)
    lo = min(v - s for _, v, s in pts)
    hi = max(v + s for _, v, s in pts)
    if hi - lo <= 0:
        lo, hi = lo - abs(lo) * 0.05 - 1e-12, hi + abs(hi) * 0.05 + 1e-12
    pad = 0.08 * (hi - lo)
    lo, hi = lo - pad, hi + pad
    x = lambda v: left + (v - lo) / (hi - lo) * width
    bottom = top + row_h * len(pts)
    parts.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="#888"/>' % (left, bottom, left + width, bottom))
    # Enough digits for the ticks to differ: the span against the magnitude.
    digits = max(3, int(math.ceil(math.log10(max(abs(lo), abs(hi)) / (hi - lo)))) + 2)
    for k in range(5):
        v = lo + (hi - lo) * k / 4
        parts.append('<text x="%.1f" y="%d" font-size="11" text-anchor="middle">%s</text>'
                     % (x(v), bottom + 16, _fmt(v, digits)))
    for i, (name, v, s) in enumerate(pts):
        y = top + row_h * i + row_h / 2
        parts.append('<text x="%d" y="%.1f" font-size="12" text-anchor="end">%s</text>' % (left - 8, y + 4, html.escape(name)))
        parts.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#1f77b4" stroke-width="2"/>'
                     % (x(v - s), y, x(v + s), y))
        parts.append('<circle cx="%.1f" cy="%.1f" r="4" fill="#1f77b4"><title>%s: %s &#177; %s %s</title></circle>'
                     % (x(v), y, html.escape(name), _fmt(v, 6), _fmt(s, 3), html.escape(unit)))
    parts.append("</svg>")
    return "".join(parts)


def html_text(rows):
    """A self-contained page: the summary table and E and alpha per experiment with their bars."""
    head = "".join("<th>%s</th>" % html.escape(c) for c in COLUMNS)
    body = []
    for r in rows:
        cells = []
        for c in COLUMNS:
            v = r[c]
            text = _fmt(v, 7) if c in NUMBERS else (v or "")
            if c == "name" and r["status"] != "failed":
                text = '<a href="%s/report.html">%s</a>' % (html.escape(r["name"], quote=True), html.escape(v))
            else:
                text = html.escape(text)
            cells.append('<td class="%s">%s</td>' % (c if c in ("status", "message") else "", text))
        body.append('<tr class="%s">%s</tr>' % (html.escape(r["status"]), "".join(cells)))
    counts = {s: sum(1 for r in rows if r["status"] == s) for s in ("ok", "untrusted", "failed")}
    return """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>flexid batch summary</title>
<style>body{font-family:sans-serif;margin:1.5em}table{border-collapse:collapse;font-size:13px}
td,th{border:1px solid #ccc;padding:3px 6px;text-align:right}td.message,td.status{text-align:left}
tr.failed{background:#fde2e2}tr.untrusted{background:#fff4d6}</style></head><body>
<h1>flexid batch summary</h1>
<p>%d experiments: %d ok, %d untrusted, %d failed. The numbers come from each run folder's fit.json
(E, alpha, their standard uncertainties, the RMS residual) and identify.json (f1 and zeta1: the first mode
that is not a harmonic). Each name links to its run's report.</p>
<table><tr>%s</tr>%s</table>
<h2>E and alpha per experiment</h2>
<div>%s</div><div>%s</div>
</body></html>
""" % (len(rows), counts["ok"], counts["untrusted"], counts["failed"], head, "".join(body),
       _bars_svg(rows, "youngs_modulus_pa", "youngs_modulus_std_pa", 1e-9, "E", "GPa"),
       _bars_svg(rows, "alpha_per_s", "alpha_std_per_s", 1.0, "alpha", "1/s"))


def write_atomically(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main(argv):
    parser = argparse.ArgumentParser(prog="batch_summary.py")
    parser.add_argument("--csv", required=True)
    parser.add_argument("--html", required=True)
    parser.add_argument("status", nargs="*")
    a = parser.parse_args(argv)
    rows = sorted((row_of(p) for p in a.status), key=lambda r: r["name"])
    write_atomically(a.csv, csv_text(rows))
    write_atomically(a.html, html_text(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
