#!/usr/bin/env python3
"""LMI solver comparison: the Ipopt backend against CSDP 6.2 and SDPA 7.3.

Kinds: `common` (a common quadratic Lyapunov function over N vertices),
`rate` (a rate-bounded affine P(rho) on N grid points) and `synthesis` (the
rate-bounded state-feedback synthesis LMI of `lpv synthesize` on N samples).

For every case (problem kind x n states x N grid points or vertices) the
lmi_compare_tool builds the problem, solves it in-process with the Ipopt
backend and with the CSDP library backend (libsdp), and exports it to SDPA
sparse format; this script then runs the Debian `csdp` and `sdpa` binaries on
the exported file (wall time of the process, as a user would run them) and
prints one table: times, the ratio Ipopt / CSDP (binary and in-process),
optimum agreement (relative difference of t* to the csdp binary), verdicts.
On cases where constraint generation applies (more than 64 sampled LMIs) a
second run of the tool solves with Ipopt without it and CSDP with it
(lpv/lmi/constraint_generation.h), so that each library solver is shown
with and without it, side by side ("=" where it does not apply: the same
solve). The ratio columns are of the libraries' defaults.

usage: lmi_compare.py --tool PATH [--sizes 2,4,8,12,16] [--points 2,10,100,1000]
                      [--kinds common,rate,synthesis] [--timeout S] [--out FILE.md] [--smoke]
                      [--no-variants]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time


def run_binary(cmd, timeout):
    start = time.monotonic()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, time.monotonic() - start
    return p, time.monotonic() - start


def number_after(text, key):
    m = re.search(re.escape(key) + r"\s*([-+0-9.eE]+)", text)
    return float(m.group(1)) if m else None


def csdp_case(path, timeout):
    p, secs = run_binary(["csdp", path, path + ".sol"], timeout)
    if p is None:
        return {"status": "timeout", "seconds": secs}
    # Our objective (min c'x) is CSDP's dual objective a'y.
    obj = number_after(p.stdout, "Dual objective value:")
    ok = "Success: SDP solved" in p.stdout
    return {"status": "solved" if ok else "failed(%d)" % p.returncode, "objective": obj,
            "seconds": secs}


def sdpa_case(path, timeout):
    out = path + ".sdpa.out"
    p, secs = run_binary(["sdpa", "-ds", path, "-o", out], timeout)
    if p is None:
        return {"status": "timeout", "seconds": secs}
    try:
        text = open(out).read()
    except OSError:
        return {"status": "failed", "seconds": secs}
    phase = re.search(r"phase.value\s*=\s*(\w+)", text)
    return {"status": phase.group(1) if phase else "failed",
            "objective": number_after(text, "objValPrimal ="), "seconds": secs}


def verdict_of(obj):
    if obj is None:
        return "unknown"
    t = -obj
    return "stable" if t > 1e-6 else ("not-certified" if t < -1e-6 else "boundary")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tool", required=True)
    ap.add_argument("--sizes", default="2,4,8,12,16")
    ap.add_argument("--points", default="2,10,100,1000")
    ap.add_argument("--kinds", default="common,rate,synthesis")
    ap.add_argument("--timeout", type=float, default=1800.0)
    ap.add_argument("--out", default="")
    ap.add_argument("--smoke", action="store_true", help="n=2, N=2 only (CI smoke run)")
    ap.add_argument("--no-variants", action="store_true",
                    help="only the libraries' defaults (no run with constraint generation "
                         "switched the other way)")
    a = ap.parse_args()
    sizes = [2] if a.smoke else [int(s) for s in a.sizes.split(",")]
    points = [2] if a.smoke else [int(s) for s in a.points.split(",")]
    kinds = a.kinds.split(",")
    tmp = tempfile.mkdtemp(prefix="lpv_lmi_bench_")
    rows = []
    header = ("| problem | n | N | LMIs | Ipopt s | Ipopt no-CG s | CSDP bin s | SDPA bin s | "
              "CSDP lib s | CSDP lib CG s | Ipopt/CSDP bin | Ipopt/CSDP lib | active (Ipopt, CSDP CG) | "
              "rel. diff t* (Ipopt, SDPA vs CSDP) | rel. diff t* (Ipopt no-CG, CSDP CG vs CSDP) | "
              "verdicts Ipopt / CSDP / SDPA |")
    lines = [header, "|" + "---|" * 16]
    print(header, flush=True)
    for kind in kinds:
        for n in sizes:
            for N in points:
                path = os.path.join(tmp, "%s_n%d_N%d.dat-s" % (kind, n, N))
                cmd = [a.tool, "--kind", kind, "--n", str(n), "--points", str(N),
                       "--seed", str(1000 * n + N), "--export", path]
                try:
                    p = subprocess.run(cmd, capture_output=True, text=True, timeout=a.timeout)
                except subprocess.TimeoutExpired:
                    # Ipopt and the CSDP library run in one process: when that is
                    # over the limit, time Ipopt alone (the CSDP library is then
                    # reported as over the limit).
                    try:
                        p = subprocess.run(cmd + ["--skip-csdp"], capture_output=True, text=True,
                                           timeout=a.timeout)
                    except subprocess.TimeoutExpired:
                        line = "| %s | %d | %d | - | in-process solves over %.0f s: not run |" % (
                            kind, n, N, a.timeout)
                        lines.append(line)
                        print(line, flush=True)
                        continue
                if p.returncode != 0:
                    print("tool failed:", p.stderr, file=sys.stderr)
                    return 1
                r = json.loads(p.stdout)
                # Skipped (over the limit): a lower bound of its time.
                r.setdefault("csdp_lib", {"status": "timeout", "seconds": a.timeout})
                if r.get("uses_cg") and not a.no_variants:
                    for only in ("ipopt_nocg", "csdp_lib_cg"):
                        vcmd = [a.tool, "--kind", kind, "--n", str(n), "--points", str(N),
                                "--seed", str(1000 * n + N), "--only", only]
                        try:
                            vp = subprocess.run(vcmd, capture_output=True, text=True,
                                                timeout=a.timeout)
                        except subprocess.TimeoutExpired:
                            r[only] = {"status": "timeout", "seconds": a.timeout}
                            continue
                        if vp.returncode != 0:
                            print("tool failed:", vp.stderr, file=sys.stderr)
                            return 1
                        r[only] = json.loads(vp.stdout)[only]
                r["csdp_bin"] = csdp_case(path, a.timeout)
                r["sdpa_bin"] = sdpa_case(path, a.timeout)
                rows.append(r)
                ip, cb, sb, cl = r["ipopt"], r["csdp_bin"], r["sdpa_bin"], r["csdp_lib"]
                ref = cb.get("objective")

                def rel(x):
                    if x is None or ref is None:
                        return "n/a"
                    return "%.1e" % (abs(x - ref) / max(1.0, abs(ref)))

                def secs(d):  # a run over the limit: its time is a lower bound
                    return (">%.0f" if d.get("status") == "timeout" else "%.3f") % d["seconds"]

                def ratio(d):
                    return ("<%.2f" if d.get("status") == "timeout" else "%.2f") % (
                        ip["seconds"] / d["seconds"])

                # "=": constraint generation does not apply (the same solve);
                # "-": not run (--no-variants).
                skipped = "-" if r.get("uses_cg") else "="

                def variant(key):
                    return secs(r[key]) if key in r else skipped

                def variant_rel(key):
                    if key not in r:
                        return skipped
                    return rel(r[key].get("objective")) if r[key].get("status") != "timeout" else "n/a"

                cg_active = ("%d" % r["csdp_lib_cg"]["active"]
                             if "active" in r.get("csdp_lib_cg", {}) else skipped)
                line = ("| %s | %d | %d | %d | %.3f | %s | %s | %s | %s | %s | %s | %s | %d, %s | "
                        "%s, %s | %s, %s | %s / %s / %s |") % (
                    kind, n, N, r["lmis"], ip["seconds"], variant("ipopt_nocg"), secs(cb), secs(sb),
                    secs(cl), variant("csdp_lib_cg"), ratio(cb), ratio(cl),
                    ip["active"], cg_active, rel(ip.get("objective")), rel(sb.get("objective")),
                    variant_rel("ipopt_nocg"), variant_rel("csdp_lib_cg"),
                    ip["verdict"], verdict_of(cb.get("objective")),
                    verdict_of(sb.get("objective")))
                lines.append(line)
                print(line, flush=True)
    ratios_bin = [r["ipopt"]["seconds"] / r["csdp_bin"]["seconds"] for r in rows]
    ratios_lib = [r["ipopt"]["seconds"] / r["csdp_lib"]["seconds"] for r in rows]
    isa = sorted({r.get("instruction_set", "unknown") for r in rows})
    summary = ("\nmedian Ipopt/CSDP-binary %.2f (max %.2f); median Ipopt/CSDP-library %.2f "
               "(max %.2f); %d cases; liblpv instruction set %s" % (
                   statistics.median(ratios_bin), max(ratios_bin),
                   statistics.median(ratios_lib), max(ratios_lib), len(rows), ", ".join(isa)))
    print(summary)
    lines.append(summary)
    # With against without constraint generation, per library solver, on the
    # cases where it applies and both finished.
    for name, with_key, without_key in (("Ipopt", "ipopt", "ipopt_nocg"),
                                        ("CSDP library", "csdp_lib_cg", "csdp_lib")):
        pairs = [(r[with_key]["seconds"], r[without_key]["seconds"]) for r in rows
                 if with_key in r and without_key in r and
                 r[with_key].get("status") != "timeout" and r[without_key].get("status") != "timeout"]
        if pairs:
            q = [w / wo for w, wo in pairs]
            cg_line = ("%s with / without constraint generation: median %.2f (min %.2f, max %.2f) "
                       "over %d cases" % (name, statistics.median(q), min(q), max(q), len(q)))
            print(cg_line)
            lines.append(cg_line)
    # Compared where the csdp binary finished; an unverified "stable" of
    # Ipopt's is not CSDP's "stable".
    finished = [r for r in rows
                if r["csdp_bin"].get("status") == "solved" and r["csdp_bin"].get("objective") is not None]
    agree = all(
        r["ipopt"]["status"] == "solved" and
        abs(r["ipopt"]["objective"] - r["csdp_bin"]["objective"]) <=
        1e-6 * max(1.0, abs(r["csdp_bin"]["objective"])) for r in finished)

    def ipopt_verdict(v):
        return {"stable(verified)": "stable"}.get(v, v)
    verdicts = all(ipopt_verdict(r["ipopt"]["verdict"]) == verdict_of(r["csdp_bin"]["objective"])
                   for r in finished)
    unfinished = len(rows) - len(finished)
    if unfinished:
        summary_csdp = " (on the %d cases the csdp binary finished)" % len(finished)
    else:
        summary_csdp = ""
    # The variants (each solver with constraint generation switched the
    # other way) against the csdp binary, where both finished.
    agree_variants = all(
        r[key].get("status") == "solved" and
        abs(r[key]["objective"] - r["csdp_bin"]["objective"]) <=
        1e-6 * max(1.0, abs(r["csdp_bin"]["objective"]))
        for r in finished for key in ("ipopt_nocg", "csdp_lib_cg")
        if key in r and r[key].get("status") != "timeout")
    tail = "optima agree to 1e-6: %s (with and without constraint generation: %s); " \
           "same verdicts: %s%s" % (agree, agree_variants, verdicts, summary_csdp)
    print(tail)
    lines.append(tail)
    if a.out:
        with open(a.out, "w") as f:
            f.write("\n".join(lines) + "\n")
    # The smoke run fails on disagreement, and when the csdp binary did not
    # solve its case (nothing was compared then); the full run reports it.
    return 0 if (not a.smoke or (agree and verdicts and unfinished == 0)) else 1


if __name__ == "__main__":
    sys.exit(main())
