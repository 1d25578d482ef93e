#!/usr/bin/python3
"""Coverage and accuracy of `pneumarm identify --model piston` on logs of the reference rig.

Draws N rigs from rig.PRIOR (seeded), writes each one's log and truth, identifies each
log with the piston model, and prints per unknown the share of 95 % intervals holding
the truth (estimates on a bound not counted) and the errors, against the targets of
the issue: dead zones and viscous friction within 10 %, Coulomb friction within 15 %,
the loop delay within half a period (0.9 ms).

    /usr/bin/python3 tests/reference_rig/coverage.py --rigs 12 --seed 1 --duration 20 \
        --pneumarm build/bin/pneumarm --out /tmp/refrig_study
"""

import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rig as reference  # noqa: E402

# unknown -> (relative target or None, absolute target or None, unit shown)
TARGETS = {
    "flow_gain_scale": (None, None),
    "dead_zone_positive_fraction": (0.10, None),
    "dead_zone_negative_fraction": (0.10, None),
    "coulomb_n": (0.15, None),
    "static_excess_n": (None, None),
    "static_n": (None, None),
    "viscous_n_s_per_m": (0.10, None),
    "null_offset_v": (None, None),
    "exhaust_edge_ratio": (None, None),
    "subsonic_index": (None, None),
    "critical_pressure_ratio": (None, None),
    "leak_supply_scale": (None, None),
    "leak_exhaust_scale": (None, None),
    "loop_delay_s": (None, 0.5 * reference.CONTROL_PERIOD_S),
}


def truth_key(name, estimates):
    """The truth an estimate is judged against: with a null offset in the fit, its dead
    zones are the valve's overlaps about that null; without, the command-referred ones;
    with the exhaust edges' ratio in the fit, the flow scale is the supply edges'."""
    if name == "flow_gain_scale" and "exhaust_edge_ratio" in estimates:
        return "supply_flow_gain_scale"
    if "null_offset_v" in estimates:
        return {"dead_zone_positive_fraction": "overlap_positive_fraction",
                "dead_zone_negative_fraction": "overlap_negative_fraction"}.get(name, name)
    return name


def run_rig(index, seed, duration_s, pneumarm, out_dir, extra_args=(), near=False, reuse=False,
            bit_s=reference.DEFAULT_BIT_S):
    """Simulates rig `index` (moved into pneumarm's class with `near`: True for every
    part of rig.NEAR_PARTS, or a list of their names), identifies its log; returns one
    record per judged unknown."""
    rig = reference.draw_rig(index, seed)
    if near is True:
        rig = reference.near_class(rig)
    elif near:
        rig = reference.near_class(rig, near)
    folder = os.path.join(out_dir, f"rig_{index:02d}")
    os.makedirs(folder, exist_ok=True)
    log = os.path.join(folder, "log.csv")
    truth_file = os.path.join(folder, "truth.json")
    kept = reuse and os.path.exists(log) and os.path.exists(truth_file)
    if kept:
        with open(truth_file) as f:
            written = json.load(f)             # the same draw and excitation (the log follows)
            kept = written["rig"] == rig and written.get("bit_s", reference.DEFAULT_BIT_S) == bit_s
        with open(log) as f:                     # and the same length
            kept = kept and sum(1 for _ in f) - 1 == int(round(duration_s / reference.CONTROL_PERIOD_S))
    if not kept:
        rows, _ = reference.simulate(rig, duration_s, seed=1000 * seed + index, bit_s=bit_s)
        reference.write_log(log, rows)
        reference.write_truth(truth_file, rig, seed, rows, bit_s=bit_s)
    with open(os.path.join(folder, "truth.json")) as f:
        p_op = json.load(f)["operating_pressure_pa"]
    result = subprocess.run([pneumarm, "identify", log, "--model", "piston", "--out",
                             os.path.join(folder, "id"), *extra_args],
                            capture_output=True, text=True)
    if result.returncode != 0:
        return {"index": index, "mass_kg": rig["mass_kg"], "failed": result.stderr.strip()[-400:],
                "records": []}
    with open(os.path.join(folder, "id", "report.json")) as f:
        report = json.load(f)
    estimates = report["piston"]["estimates"] if "piston" in report else report["estimates"]
    # the flow scales' truths against pneumarm's law as fitted: its b and m where the
    # fit identified them
    law = None
    if "subsonic_index" in estimates or "critical_pressure_ratio" in estimates:
        law = (estimates.get("critical_pressure_ratio", {}).get("value", reference.PNEUMARM_CRITICAL_RATIO),
               estimates.get("subsonic_index", {}).get("value", 0.5))
    truth = reference.truth(rig, p_op, law)
    records = []
    for name, e in estimates.items():
        key = truth_key(name, estimates)
        if key not in truth or name not in TARGETS:
            continue
        t = truth[key]["value"]
        lo, hi = e["ci95"]
        # the interval without the model-mismatch part (before it was added: the same)
        rlo, rhi = e.get("ci95_robust", e["ci95"])
        records.append({
            "unknown": name, "truth": t, "value": e["value"], "ci95": [lo, hi],
            "ci95_robust": [rlo, rhi], "interval": e.get("interval", {}),
            "identified": not e.get("at_bound", False),
            "holds": lo <= t <= hi,
            "holds_robust": rlo <= t <= rhi,
            "error": e["value"] - t,
            "relative_error": (e["value"] - t) / t if t != 0 else None,
            "maps": truth[key]["maps"]})
    piston = report.get("piston", report)
    switched = {c["name"]: c for c in piston.get("optional_unknowns", {}).get("candidates", [])}
    # whether the log pins C_f whatever the Stribeck shape (the force balance on the
    # pressures, identify/friction_shape), and whether its spread holds the truth
    shape = piston.get("friction_shape_profile", {})
    shape_profile = None
    if shape.get("computed"):
        lo, hi = shape["viscous_n_s_per_m_over_admissible"]
        t = truth["viscous_n_s_per_m"]["value"]
        shape_profile = {"pinned": shape["viscous_pinned"], "viscous_span": [lo, hi],
                         "holds_truth": lo <= t <= hi, "speed_p99_m_per_s": shape["speed_p99_m_per_s"],
                         "best_exponent": shape["best_exponent"]}
    return {"index": index, "mass_kg": rig["mass_kg"], "records": records,
            "friction_shape_profile": shape_profile,
            "nrmse_y_validation": piston.get("nrmse_y_validation"),
            "loop_delay_truth": {k: truth["loop_delay_s"][k] for k in ("loop_only_s", "spool_lag_beyond_pneumarm_s")},
            "optional": {k: {"switched_on": c["switched_on"], "value_when_free": c["value_when_free"],
                             "ci95_when_free": c["ci95_when_free"],
                             "truth": truth.get(k, {}).get("value")} for k, c in switched.items()}}


def median(values):
    """The median of a list (nan when empty)."""
    v = sorted(values)
    if not v:
        return float("nan")
    return v[len(v) // 2] if len(v) % 2 else 0.5 * (v[len(v) // 2 - 1] + v[len(v) // 2])


def meets(name, record):
    rel, absolute = TARGETS[name]
    if rel is not None and record["relative_error"] is not None:
        return abs(record["relative_error"]) <= rel
    if absolute is not None:
        return abs(record["error"]) <= absolute
    return None


def summarise(rigs):
    """Per unknown: intervals holding the truth, errors, targets met (identified estimates)."""
    table = {}
    for r in rigs:
        for rec in r["records"]:
            row = table.setdefault(rec["unknown"], {"n": 0, "holds": 0, "holds_robust": 0,
                                                     "at_bound": 0, "errors": [], "met": 0,
                                                     "judged": 0, "width_over_error": [],
                                                     "robust_width_over_error": []})
            if not rec["identified"]:
                row["at_bound"] += 1
                continue
            row["n"] += 1
            row["holds"] += rec["holds"]
            row["holds_robust"] += rec["holds_robust"]
            # the half-width over the absolute error: at least 1 where the interval holds
            err = abs(rec["error"])
            if err > 0:
                row["width_over_error"].append(0.5 * (rec["ci95"][1] - rec["ci95"][0]) / err)
                row["robust_width_over_error"].append(
                    0.5 * (rec["ci95_robust"][1] - rec["ci95_robust"][0]) / err)
            relative = rec["relative_error"]
            if relative is None:            # a truth of 0 (F_s = F_c): the error itself
                row["absolute"] = True
            row["errors"].append(rec["error"] if row.get("absolute") or rec["unknown"] == "loop_delay_s"
                                 else relative)
            m = meets(rec["unknown"], rec)
            if m is not None:
                row["judged"] += 1
                row["met"] += m
    total_n = sum(v["n"] for v in table.values())
    total_holds = sum(v["holds"] for v in table.values())
    return table, total_holds, total_n


def print_table(rigs, table, total_holds, total_n, out=sys.stdout):
    failed = [r for r in rigs if "failed" in r]
    print(f"rigs: {len(rigs)} ({len(failed)} refused or failed)", file=out)
    for r in failed:
        print(f"  rig {r['index']}: {r['failed']}", file=out)
    print(f"{'unknown':30s} {'holds':>8s} {'robust':>8s} {'bound':>5s} {'target met':>10s}  "
          "half-width / |error| (median: with mismatch, robust)  errors", file=out)
    for name, row in table.items():
        if name in ("loop_delay_s", "null_offset_v"):
            errs = ", ".join(f"{1e3 * e:+.2f}" for e in row["errors"]) + (
                " ms" if name == "loop_delay_s" else " mV")
        elif row.get("absolute"):
            errs = ", ".join(f"{e:+.3g}" for e in row["errors"]) + " (absolute, the truth is 0)"
        else:
            errs = ", ".join(f"{100 * e:+.1f}" for e in row["errors"]) + " %"
        met = f"{row['met']}/{row['judged']}" if row["judged"] else "-"
        widths = f"{median(row['width_over_error']):.3g}, {median(row['robust_width_over_error']):.3g}"
        print(f"{name:30s} {row['holds']:>3d}/{row['n']:<4d} {row['holds_robust']:>3d}/{row['n']:<4d} "
              f"{row['at_bound']:>5d} {met:>10s}  {widths}  {errs}", file=out)
    share = total_holds / total_n if total_n else float("nan")
    robust = sum(v["holds_robust"] for v in table.values())
    print(f"{'all':30s} {total_holds:>3d}/{total_n:<4d} = {100 * share:.0f} % of the 95 % intervals "
          f"hold the truth (target >= 80 %); without the mismatch part {robust}/{total_n}", file=out)


def markdown_table(table, total_holds, total_n):
    """The table of docs/identify.md: per unknown, intervals holding the truth, the
    target met, median and largest absolute error."""
    lines = ["| unknown | 95 % intervals holding the truth | on a bound | target met | median abs. error | largest |",
             "|---|---|---|---|---|---|"]
    for name, row in table.items():
        errors = sorted(abs(e) for e in row["errors"])
        scale, unit = (1e3, " ms") if name in ("loop_delay_s", "null_offset_v") else (100.0, " %")
        if row.get("absolute"):
            scale, unit = 1.0, " N (absolute, the truth is 0)"
        if name == "null_offset_v":
            unit = " mV"
        median = f"{scale * errors[len(errors) // 2]:.2f}{unit}" if errors else "-"
        largest = f"{scale * errors[-1]:.2f}{unit}" if errors else "-"
        met = f"{row['met']} / {row['judged']}" if row["judged"] else "-"
        lines.append(f"| `{name}` | {row['holds']} / {row['n']} | {row['at_bound']} | {met} | {median} | {largest} |")
    share = 100.0 * total_holds / total_n if total_n else float("nan")
    lines.append(f"| all | **{total_holds} / {total_n} = {share:.0f} %** | | | | |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rigs", type=int, default=12, help="how many rigs to draw")
    ap.add_argument("--first", type=int, default=0, help="the first rig's index")
    ap.add_argument("--seed", type=int, default=1, help="the study's seed (the prior's draws)")
    ap.add_argument("--duration", type=float, default=20.0, help="each log's length [s]")
    ap.add_argument("--pneumarm", default="build/bin/pneumarm", help="the CLI to judge")
    ap.add_argument("--out", required=True, help="folder for the logs, truths and fits")
    ap.add_argument("--near-class", action="store_true",
                    help="each rig moved next to pneumarm's model class (rig.near_class): "
                         "what the fit does when only friction, delay side and noise differ")
    ap.add_argument("--optional", default="",
                    help="passed to `identify --optional`: optional unknowns tried beside the default")
    ap.add_argument("--robot", default="",
                    help="passed to `identify --robot`: the base profile the fit starts from "
                         "(default: config/robot.yaml)")
    ap.add_argument("--bit-ms", type=float, default=1e3 * reference.DEFAULT_BIT_S,
                    help="the excitation's PRBS bit [ms] (rig.simulate's bit_s): 40 keeps the piston "
                         "below about 50 mm/s, 100 slides it at up to 0.25-0.4 m/s")
    ap.add_argument("--reuse-logs", action="store_true",
                    help="keep a rig's log.csv and truth.json already in --out when they hold the "
                         "same draw and length (the logs are deterministic), simulate the others")
    ap.add_argument("--friction-from", default="",
                    help="passed to `identify --friction-from`: one of the names `identify --help` "
                         "lists (default: identify's)")
    ap.add_argument("--structure", default="",
                    help="passed to `identify --structure`: on or off (default: identify's)")
    ap.add_argument("--near", default="",
                    help="a comma-separated list of rig.NEAR_PARTS (" + ", ".join(reference.NEAR_PARTS) +
                         "): each rig moved next to pneumarm's class in these parts only (the "
                         "ablation; --near-class is all of them)")
    args = ap.parse_args()
    parts = [p for p in args.near.split(",") if p]
    unknown = [p for p in parts if p not in reference.NEAR_PARTS]
    if unknown:
        ap.error(f"--near {args.near}: unknown part(s) {', '.join(unknown)} "
                 f"(one of {', '.join(reference.NEAR_PARTS)})")
    if parts and args.near_class:
        ap.error("--near and --near-class exclude each other (--near-class is every part)")
    near = True if args.near_class else parts
    if not 2.0 * 1e3 * reference.CONTROL_PERIOD_S <= args.bit_ms <= 1000.0:
        ap.error(f"--bit-ms {args.bit_ms}: outside [{2e3 * reference.CONTROL_PERIOD_S:g}, 1000] ms "
                 "(two control periods to a second)")
    if args.rigs < 1 or args.duration < 2.0:
        ap.error("--rigs must be at least 1 and --duration at least 2 s")
    if not os.access(args.pneumarm, os.X_OK):
        ap.error(f"--pneumarm {args.pneumarm}: not an executable")
    os.makedirs(args.out, exist_ok=True)
    rigs = []
    for i in range(args.first, args.first + args.rigs):
        extra = (["--optional", args.optional] if args.optional else []) + (
            ["--robot", args.robot] if args.robot else []) + (
            ["--friction-from", args.friction_from] if args.friction_from else []) + (
            ["--structure", args.structure] if args.structure else [])
        r = run_rig(i, args.seed, args.duration, args.pneumarm, args.out, extra_args=extra, near=near,
                    reuse=args.reuse_logs, bit_s=1e-3 * args.bit_ms)
        rigs.append(r)
        status = "failed" if "failed" in r else f"nrmse_y {r['nrmse_y_validation']:.3f}"
        if r.get("friction_shape_profile"):
            fs = r["friction_shape_profile"]
            status += (f"; C_f {'pinned' if fs['pinned'] else 'NOT pinned'} by the log (over the "
                       f"Stribeck shapes {fs['viscous_span'][0]:.4g}..{fs['viscous_span'][1]:.4g} N s/m, "
                       f"{'holds' if fs['holds_truth'] else 'misses'} the truth; speeds to "
                       f"{1e3 * fs['speed_p99_m_per_s']:.0f} mm/s)")
        for k, c in r.get("optional", {}).items():
            truth = "none in the rig's terms" if c["truth"] is None else f"{c['truth']:.4g}"
            status += (f"; {k} {'ON' if c['switched_on'] else 'off'} (free {c['value_when_free']:.4g} "
                       f"in [{c['ci95_when_free'][0]:.4g}, {c['ci95_when_free'][1]:.4g}], truth {truth})")
        print(f"rig {i} ({r['mass_kg']} kg): {status}", file=sys.stderr, flush=True)
    table, holds, n = summarise(rigs)
    print_table(rigs, table, holds, n)
    print()
    print(markdown_table(table, holds, n))
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump({"args": vars(args), "rigs": rigs,
                   "table": table, "holds": holds, "judged": n}, f, indent=1)


if __name__ == "__main__":
    main()
