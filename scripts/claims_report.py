#!/usr/bin/python3
"""The paper's claims judged on a randomised-world study: paired differences and climb probabilities.

Usage: claims_report.py DIR [--protocol config/study_protocol.yaml] [--check]

Reads DIR/runs.csv (hexapod_experiment --world randomised: one world per seed, the same for every
controller) and the protocol (its SESOI and bootstrap settings, fixed before the runs). Writes
DIR/claims.md, deterministic for given data (the bootstrap is seeded), so a test can regenerate it
from the committed CSV and compare. With --check it writes nothing and exits 1 if DIR/claims.md
differs from what the data gives.

For each slope and heading, and each pair (controller, comparator): the per-world differences of
  climbed      1 if the run did the protocol's fixed task (walked its distance along the heading in
               the time limit, never overturned or held), else 0
  time         seconds to do the task, worlds where both did it
  margin       the true minimum margin over every walking sample (mm), worlds where neither overturned;
               beside it the same over settled supports only (the swaps' 20 ms slivers left out)
  outside      seconds with the centre of mass outside the feet per metre walked (s/m), worlds where
               both walked at least 1 cm forward
with a paired bootstrap 95 % interval over the worlds and the protocol's verdict: "equal" (the
interval inside +-SESOI), "inconclusive" (it crosses +-SESOI), "higher"/"lower" (entirely beyond).
Per controller and heading: P(climb) against slope by a logistic fit (a weak ridge keeps it finite
when the data separate), the slopes of 50 % and 90 % climb with bootstrap intervals over worlds.
"""
import argparse
import csv
import math
import os
import sys
import zlib

import numpy as np

BEGIN, END = "<!-- claims_report.py: begin -->", "<!-- claims_report.py: end -->"
COMPARISONS = [  # (controller, comparator): the paper's claims and the baselines that isolate them
    ("fuzzy-tuned", "none"), ("fuzzy-tuned", "guard"), ("fuzzy-tuned", "linear-tuned"), ("linear-tuned", "none"),
    ("fuzzy", "none"), ("fuzzy", "guard"), ("guard", "none"), ("fuzzy", "linear-small"), ("fuzzy", "linear-large"),
    ("linear-small", "none"),
]
HEADLINE = [  # the README's table: (controller, its comparators)
    ("fuzzy-tuned", ("none", "guard", "linear-tuned")),
    ("fuzzy", ("none", "guard", "linear-small")),
]


def load_protocol(path):
    """The few keys this script needs, from the protocol's plain YAML (no yaml module needed)."""
    import re
    text = open(path).read()
    def num(key):
        m = re.search(r"^\s*%s:\s*([-0-9.]+)" % key, text, re.M)
        if not m:
            sys.exit(f"claims_report: {path}: no {key}")
        return float(m.group(1))
    m = re.search(r"bootstrap:\s*\{resamples:\s*(\d+),\s*seed:\s*(\d+)\}", text)
    if not m:
        sys.exit(f"claims_report: {path}: no bootstrap: {{resamples: N, seed: S}}")
    return {"margin_mm": num("true_min_margin_mm"), "time_fraction": num("task_time_fraction"),
            "outside_s_per_m": num("outside_s_per_m"), "task_m": num("distance_m"), "time_limit_s": num("time_limit_s"),
            "climb_rate": num("climb_rate"), "climb_slope_deg": num("climb_slope_deg"),
            "resamples": int(m.group(1)), "seed": int(m.group(2))}


def number(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return math.nan
    return x


def load_runs(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if not r.get("error")]
    if not rows:
        sys.exit(f"claims_report: {path}: no runs")
    if "world_seed" not in rows[0]:
        sys.exit(f"claims_report: {path}: no world columns (run hexapod_experiment --world randomised)")
    runs = {}
    for r in rows:
        key = (float(r["slope_deg"]), float(r["direction_deg"]), r["controller"], int(r["seed"]))
        runs[key] = {"climbed": float(r["climbed"]), "time": number(r.get("task_time_s")) if r["climbed"] == "1" else math.nan,
                     "outside": number(r.get("outside_s_per_m")),
                     "margin": 1e3 * number(r.get("true_min_margin_all_m", "nan")),
                     "settled": 1e3 * number(r["true_min_margin_m"]), "overturned": r["overturned"] == "1",
                     "held": r["held"] == "1"}
    return runs


def verdict(lo, hi, sesoi):
    if -sesoi < lo and hi < sesoi:
        return "equal"
    if lo >= sesoi:
        return "higher"
    if hi <= -sesoi:
        return "lower"
    return "inconclusive"


def stream(seed, key):
    """A bootstrap stream of its own per figure: adding a comparison leaves the others' intervals alone."""
    return np.random.default_rng([seed, zlib.crc32(key.encode())])


def paired(diffs, rng, resamples):
    d = np.asarray(diffs, dtype=float)
    idx = rng.integers(0, len(d), size=(resamples, len(d)))
    means = d[idx].mean(axis=1)
    return float(d.mean()), float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def logistic(x, y, ridge=1e-2):
    """Penalised logistic regression of y (0/1) on x by Newton steps; returns (a, b)."""
    X = np.column_stack([np.ones_like(x), x - 23.0])  # centred: the ridge acts on the slope term only
    w = np.zeros(2)
    for _ in range(100):
        p = 1.0 / (1.0 + np.exp(-np.clip(X @ w, -30, 30)))
        g = X.T @ (y - p) - np.array([0.0, ridge * w[1]])
        H = -(X.T * (p * (1 - p))) @ X - np.diag([1e-9, ridge])
        step = np.linalg.solve(H, g)
        w -= step
        if np.abs(step).max() < 1e-10:
            break
    a, b = w[0] - 23.0 * w[1], w[1]
    return a, b


def climb_slope(a, b, p):
    if b >= 0:  # climbing does not get harder with the slope: no such slope in these data
        return math.nan
    return (math.log(p / (1 - p)) - a) / b


def report(runs, proto):
    slopes = sorted({k[0] for k in runs})
    headings = sorted({k[1] for k in runs})
    controllers = sorted({k[2] for k in runs})
    seeds = sorted({k[3] for k in runs})
    out = ["# The paper's claims on randomised worlds", "",
           f"{len(runs)} runs: slopes {', '.join('%g' % s for s in slopes)} deg, headings "
           f"{', '.join('%g' % h for h in headings)} deg, {len(seeds)} worlds (seeds {seeds[0]}-{seeds[-1]}), "
           f"controllers {', '.join(controllers)}. Paired over worlds, 95 % bootstrap intervals "
           f"({proto['resamples']} resamples). The task: walk {proto['task_m']:g} m along the heading within "
           f"{proto['time_limit_s']:g} s of simulated time. SESOI: climb rate {proto['climb_rate']:.2f}, time to finish "
           f"{100 * proto['time_fraction']:.0f} % of the comparator's, true minimum margin {proto['margin_mm']:g} mm, "
           f"time outside the feet {proto['outside_s_per_m']:g} s/m, climb slope {proto['climb_slope_deg']:g} deg.", ""]
    out += ["## Paired differences", "",
            "| slope | heading | controller - comparator | task done (share) | time to finish (s) | true min margin, all walking samples (mm) | the same, settled supports only (mm) | COM outside the feet (s/m) |",
            "|---:|---:|---|---|---|---|---|---|"]
    for s in slopes:
        for h in headings:
            for a, b in COMPARISONS:
                if a not in controllers or b not in controllers:
                    continue
                cells = []
                pairs = [(runs[(s, h, a, k)], runs[(s, h, b, k)]) for k in seeds if (s, h, a, k) in runs and (s, h, b, k) in runs]
                if not pairs:
                    continue
                d = [x["climbed"] - y["climbed"] for x, y in pairs]
                m, lo, hi = paired(d, stream(proto["seed"], f"{s}/{h}/{a}/{b}/climbed"), proto["resamples"])
                cells.append(f"{m:+.2f} [{lo:+.2f}, {hi:+.2f}] {verdict(lo, hi, proto['climb_rate'])}")
                tm = [(x["time"], y["time"]) for x, y in pairs if math.isfinite(x["time"]) and math.isfinite(y["time"])]
                sesoi = {"margin": proto["margin_mm"], "settled": proto["margin_mm"], "outside": proto["outside_s_per_m"],
                         "time": proto["time_fraction"] * (abs(np.mean([y for _, y in tm])) if tm else 0.0)}
                for metric, fmt in (("time", "%+.1f"), ("margin", "%+.1f"), ("settled", "%+.1f"), ("outside", "%+.2f")):
                    mg = [(x[metric], y[metric]) for x, y in pairs if math.isfinite(x[metric]) and math.isfinite(y[metric])]
                    if len(mg) >= 2:  # the filtered margin beside the unfiltered one, never instead
                        m, lo, hi = paired([x - y for x, y in mg], stream(proto["seed"], f"{s}/{h}/{a}/{b}/{metric}"), proto["resamples"])
                        cells.append(f"{fmt % m} [{fmt % lo}, {fmt % hi}] {verdict(lo, hi, sesoi[metric])} (n = {len(mg)})")
                    else:
                        cells.append(f"- (n = {len(mg)})")
                out.append(f"| {s:g} | {h:g} | {a} - {b} | " + " | ".join(cells) + " |")
    out += ["", "## Headline: 26 deg uphill", "",
            f"Heading 0, the {len(seeds)} worlds of the test set; counts of worlds.", "",
            "| controller | task done | overturned | held (guard timeout) | time to finish (s, median of those done) | COM outside the feet (s/m, median) |",
            "|---|---:|---:|---:|---:|---:|"]
    for c in controllers:
        g = [runs[(26.0, 0.0, c, k)] for k in seeds if (26.0, 0.0, c, k) in runs]
        if not g:
            continue
        times = [r["time"] for r in g if math.isfinite(r["time"])]
        outside = [r["outside"] for r in g if math.isfinite(r["outside"])]
        med = lambda v, f: (f % float(np.median(v))) if v else "-"  # noqa: E731
        out.append(f"| {c} | {int(sum(r['climbed'] for r in g))}/{len(g)} | {sum(r['overturned'] for r in g)}/{len(g)} | "
                   f"{sum(r['held'] for r in g)}/{len(g)} | {med(times, '%.1f')} | {med(outside, '%.2f')} |")
    out += ["", "## Climb probability against slope", "",
            "Logistic fits of climbed (0/1) on slope per controller and heading; the intervals resample the "
            "worlds, the same resamples for every controller, so the differences below are paired. A slope "
            "outside the tested range is reported as such, not extrapolated.", "",
            "| controller | heading | climbed per slope | 50 % climb slope (deg) | 90 % climb slope (deg) |",
            "|---|---:|---|---|---|"]
    lo_s, hi_s = slopes[0], slopes[-1]
    pick_rng = stream(proto["seed"], "climb-slope-worlds")  # the same world resamples for every controller
    picks = [pick_rng.choice(np.array(seeds), size=len(seeds), replace=True) for _ in range(max(200, proto["resamples"] // 10))]

    def fit_slopes(c, h, world_pick=None):
        """(kind, 50 %, 90 %, x, y): kind fit, or below/above (climbed at no tested slope / at every
        one), or separated (every slope up to one climbed, every slope from the next failed: the
        50 % slope lies between them and a fit would only place it by its penalty)."""
        xs, ys = [], []
        for k in (seeds if world_pick is None else world_pick):
            for s in slopes:
                r = runs.get((s, h, c, int(k)))
                if r is not None:
                    xs.append(s)
                    ys.append(r["climbed"])
        x, y = np.array(xs), np.array(ys)
        if len(y) == 0:
            return "none", math.nan, math.nan, x, y
        if y.min() == y.max():
            return ("above" if y[0] == 1 else "below"), math.nan, math.nan, x, y
        top_climbed, low_failed = x[y == 1].max(), x[y == 0].min()
        if top_climbed < low_failed:
            return "separated", (top_climbed, low_failed), math.nan, x, y
        a, b = logistic(x, y)
        return "fit", climb_slope(a, b, 0.5), climb_slope(a, b, 0.9), x, y

    def bounds(kind, v, boot):
        """(estimate or nan, low, high) of a 50 % or 90 % slope."""
        if kind == "above":
            return math.nan, hi_s, math.inf
        if kind == "below":
            return math.nan, -math.inf, lo_s
        if kind == "separated":
            return math.nan, v[0], v[1]
        boot = [q for q in boot if math.isfinite(q)]
        if not math.isfinite(v) or not boot:
            return math.nan, math.nan, math.nan
        return v, float(np.percentile(boot, 2.5)), float(np.percentile(boot, 97.5))

    def shown(kind, v, boot):
        if kind == "above":
            return f"above {hi_s:g}"
        if kind == "below":
            return f"below {lo_s:g}"
        if kind == "separated":
            return f"between {v[0]:g} and {v[1]:g}"
        e, lo, hi = bounds(kind, v, boot)
        if not math.isfinite(e):
            return "-"
        return f"{e:.1f} [{lo:.1f}, {hi:.1f}]" + (" (beyond the tested slopes)" if e < lo_s or e > hi_s else "")

    fifty = {}  # (controller, heading) -> (kind, estimate, [bootstrap values])
    headline = ["| controller | heading | its 50 % climb slope (deg) | - no control | - guard only | - linear PD (tuned, or the paper's gains) |",
                "|---|---:|---|---|---|---|"]
    headline_cells = {}
    for c in controllers:
        for h in headings:
            kind, s50, s90, x, y = fit_slopes(c, h)
            if kind == "none":
                continue
            b50, b90 = [], []
            if kind == "fit":
                for pick in picks:
                    k2, p50, p90, _, _ = fit_slopes(c, h, pick)
                    # A resample that separates: the middle of its bracket (where a fit would put it).
                    b50.append(p50 if k2 == "fit" else sum(p50) / 2 if k2 == "separated" else math.nan)
                    b90.append(p90 if k2 == "fit" else math.nan)
            fifty[(c, h)] = (kind, s50, b50)
            counts = ", ".join(f"{s:g}: {int(y[x == s].sum())}/{int((x == s).sum())}" for s in slopes)
            out.append(f"| {c} | {h:g} | {counts} | {shown(kind, s50, b50)} | "
                       f"{shown(kind, s90, b90) if kind == 'fit' else shown(kind, s50, b50)} |")
    out += ["", "### The 50 % climb slope, paired differences", "",
            f"SESOI {proto['climb_slope_deg']:g} deg. Where a controller's 50 % slope is not estimated (it climbed at "
            "no tested slope, at every one, or its data separate between two slopes) the difference is bounded "
            "by what is known, and the verdict is taken on those bounds.", "",
            "| heading | controller - comparator | difference (deg) |", "|---:|---|---|"]
    for h in headings:
        for a, b in COMPARISONS:
            if (a, h) not in fifty or (b, h) not in fifty:
                continue
            (ka, ea, ba), (kb, eb, bb) = fifty[(a, h)], fifty[(b, h)]
            if ka == "fit" and kb == "fit":
                d = [x - y for x, y in zip(ba, bb) if math.isfinite(x) and math.isfinite(y)]
                lo, hi = np.percentile(d, 2.5), np.percentile(d, 97.5)
                cell = f"{ea - eb:+.1f} [{lo:+.1f}, {hi:+.1f}] {verdict(lo, hi, proto['climb_slope_deg'])}"
            else:
                _, la, ha = bounds(ka, ea, ba)
                _, lb, hb = bounds(kb, eb, bb)
                lo, hi = la - hb, ha - lb
                if not (math.isnan(lo) or math.isnan(hi)):
                    part = ("at least %+.1f" % lo) if math.isinf(hi) else ("at most %+.1f" % hi) if math.isinf(lo) \
                        else "between %+.1f and %+.1f" % (lo, hi)
                    cell = f"{part} {verdict(lo, hi, proto['climb_slope_deg'])} (bounded)"
                else:
                    cell = "not estimable in the tested range"
            out.append(f"| {h:g} | {a} - {b} | {cell} |")
            headline_cells[(h, a, b)] = cell
    for c, comparators in HEADLINE:
        for h in headings:
            if (c, h) not in fifty:
                continue
            kind, e, boot = fifty[(c, h)]
            row = [shown(kind, e, boot)] + [f"{headline_cells.get((h, c, b), '-')} ({b})" if b.startswith("linear") else
                                            headline_cells.get((h, c, b), "-") for b in comparators]
            headline.append(f"| {c} | {h:g} | " + " | ".join(row) + " |")
    out += ["", "### The README's table", ""] + headline
    out.append("")
    return "\n".join(out), "\n".join(headline)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--protocol", default=os.path.join(os.path.dirname(__file__), "..", "config", "study_protocol.yaml"))
    ap.add_argument("--check", action="store_true", help="compare with DIR/claims.md (and --readme) instead of writing")
    ap.add_argument("--readme", help="also the table between the claims markers of this file (the README)")
    args = ap.parse_args()
    text, headline = report(load_runs(os.path.join(args.dir, "runs.csv")), load_protocol(args.protocol))
    path = os.path.join(args.dir, "claims.md")
    readme_old = readme_new = None
    if args.readme:
        readme_old = open(args.readme).read()
        begin, end = readme_old.find(BEGIN), readme_old.find(END)
        if begin < 0 or end < begin:
            print(f"claims_report: {args.readme} has no {BEGIN} ... {END} block", file=sys.stderr)
            return 2
        readme_new = readme_old[:begin + len(BEGIN)] + "\n" + headline + "\n" + readme_old[end:]
    if args.check:
        old = open(path).read() if os.path.exists(path) else ""
        stale = [p for p, a, b in ((path, old, text), (args.readme, readme_old, readme_new)) if p and a != b]
        if stale:
            print(f"claims_report: {', '.join(stale)} not what {args.dir}/runs.csv gives; regenerate with "
                  f"scripts/claims_report.py {args.dir}" + (f" --readme {args.readme}" if args.readme else ""), file=sys.stderr)
            return 1
        print(f"claims_report: {path} matches the data" + (f", and so does {args.readme}" if args.readme else ""))
        return 0
    with open(path, "w") as f:
        f.write(text)
    if args.readme:
        with open(args.readme, "w") as f:
            f.write(readme_new)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
