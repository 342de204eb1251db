#!/usr/bin/env python3
"""Checks bench_phases' JSON output (--benchmark_format=json) for what a
phase profile must hold: every counter present, the step's parts positive
where the run does them, thread 0's search, evaluation and sums within its
pair forces, rebuilds counted, and a throughput.

usage: bench_phases --benchmark_format=json ... | check_phases.py
"""
import json
import sys

COUNTERS = ["first_pass_ms", "rebuild_check_ms", "rebuild_ms", "pair_forces_ms", "search_ms", "evaluation_ms",
            "sums_ms", "walls_kick_ms", "total_ms", "rebuilds_per_1000", "contacts"]
POSITIVE = ["first_pass_ms", "rebuild_ms", "pair_forces_ms", "search_ms", "evaluation_ms", "total_ms",
            "rebuilds_per_1000", "contacts"]


def main():
    runs = [b for b in json.load(sys.stdin)["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
    problems = []
    if not runs:
        problems.append("no benchmark ran")
    for b in runs:
        name = b["name"]
        missing = [c for c in COUNTERS if c not in b]
        if missing:
            problems.append(f"{name}: no {', '.join(missing)}")
            continue
        problems += [f"{name}: {c} = {b[c]}, not positive" for c in POSITIVE if not b[c] > 0]
        inside = b["search_ms"] + b["evaluation_ms"] + b["sums_ms"]
        if inside > 1.01 * b["pair_forces_ms"]:
            problems.append(f"{name}: search + evaluation + sums {inside:.4f} ms exceed the pair forces' "
                            f"{b['pair_forces_ms']:.4f} ms")
        if not b.get("items_per_second", 0) > 0:
            problems.append(f"{name}: no particle-steps per second")
        print(f"{name}: {b['total_ms']:.3f} ms per step, {b['items_per_second'] / 1e6:.2f} million particle-steps/s, "
              f"{b['rebuilds_per_1000']:.1f} rebuilds per 1000 steps")
    for p in problems:
        print("check_phases: " + p)
    print("phase profile " + ("incomplete" if problems else "complete"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
