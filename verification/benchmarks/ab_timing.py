#!/usr/bin/env python3
"""A/B timing of isph runs: the ratio of two (or more) configurations measured
in one script, alternating, so that they share the machine and its load.

A configuration is a binary and its `--set` overrides, written
`LABEL=BINARY[:key=value,key=value...]`. Each repetition runs every
configuration once, in turn, on one thread (OMP_NUM_THREADS=1 unless
--threads says otherwise), and reads the run's own record (run.json:
wall_time_s, timings_s, load_average_1min_at_start; steps.csv: the mean
ppe_iterations) and the CPU time the child process used (user + system,
from getrusage). Printed: per configuration the median and spread of the
wall time, the median CPU time, each phase, the mean iterations, the load
beside them, and the ratio of each median to the first configuration's.
On a loaded machine the wall time includes waiting for a core; the CPU
time does not (it still shares caches and memory bandwidth), so quote the
CPU ratio there, with the load.

    verification/benchmarks/ab_timing.py reproduce/scenes/ko_dam_break.json \
        base=/tmp/isph_base new=build/src/isph --reps 3

Timings are reported, never asserted (a shared machine's load moves them);
the ratio of alternating runs is the number to quote, with the load.
"""
import argparse
import csv
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile


def parse_config(text):
    label, _, rest = text.partition("=")
    binary, _, sets = rest.partition(":")
    if not label or not binary:
        sys.exit(f"ab_timing: configuration '{text}' is not LABEL=BINARY[:key=value,...]")
    return label, binary, [s for s in sets.split(",") if s]


def run_once(scene, binary, sets, threads, out):
    shutil.rmtree(out, ignore_errors=True)
    cmd = [binary, "run", scene, "--out", out]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if done.returncode != 0:
        sys.exit(f"ab_timing: {' '.join(cmd)} exited {done.returncode}: {done.stderr.strip()[-400:]}")
    with open(os.path.join(out, "run.json")) as f:
        record = json.load(f)
    with open(os.path.join(out, "steps.csv")) as f:
        its = [float(r["ppe_iterations"]) for r in csv.DictReader(f) if r.get("ppe_iterations")]
    record["cpu_time_s"] = cpu
    return record, (sum(its) / len(its) if its else float("nan"))


def safe_ratio(value, base):
    return value / base if base else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene")
    ap.add_argument("configs", nargs="+", help="LABEL=BINARY[:key=value,...]")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    configs = [parse_config(c) for c in args.configs]
    results = {label: [] for label, _, _ in configs}
    work = tempfile.mkdtemp(prefix="ab_timing_")
    for rep in range(args.reps):
        for label, binary, sets in configs:
            record, its = run_once(args.scene, binary, sets, args.threads, os.path.join(work, label))
            results[label].append((record, its))
            print(f"rep {rep + 1} {label}: {record['wall_time_s']:.3f} s, load {record.get('load_average_1min_at_start')}",
                  file=sys.stderr)
    shutil.rmtree(work, ignore_errors=True)
    base = cpu_base = None
    print(f"scene {args.scene}, {args.threads} thread(s), {args.reps} alternating repetitions")
    for label, _, sets in configs:
        runs = results[label]
        wall = [r["wall_time_s"] for r, _ in runs]
        cpu = [r["cpu_time_s"] for r, _ in runs]
        med = statistics.median(wall)
        cpu_med = statistics.median(cpu)
        base = base or med
        cpu_base = cpu_base or cpu_med
        loads = [r.get("load_average_1min_at_start") for r, _ in runs]
        phases = {}
        for r, _ in runs:
            for k, v in r.get("timings_s", {}).items():
                phases.setdefault(k, []).append(v)
        phase_text = ", ".join(f"{k} {statistics.median(v):.3f}" for k, v in sorted(phases.items()))
        its = statistics.mean(i for _, i in runs)
        print(f"{label:>12}: wall {med:.3f} s (min {min(wall):.3f}, max {max(wall):.3f}), "
              f"ratio {med / base:.3f}; CPU {cpu_med:.3f} s, ratio {safe_ratio(cpu_med, cpu_base):.3f}; PPE iterations/step {its:.2f}, load {loads}; {phase_text}"
              + (f"; set {' '.join(sets)}" if sets else ""))


if __name__ == "__main__":
    main()
