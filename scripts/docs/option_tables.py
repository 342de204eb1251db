#!/usr/bin/env python3
"""The option tables of docs/options.md, made from each program's --help.

    option_tables.py --bin BUILD/examples --source SOURCE_DIR > docs/options.md
    option_tables.py --bin BUILD/examples --source SOURCE_DIR --check docs/options.md

Every program's --help (CLI11's layout: a description, "Usage:", then groups
of "  --flag TYPE=DEFAULT   description" lines) becomes one table per group:
option, value, default, what it does. The source directory in defaults (the
paper's tables that chain1d reads) is written as <source>, so the file does
not depend on where the project is checked out. --check exits 1, with a
diff, when the file differs from what the programs say now.
"""
import argparse
import difflib
import os
import re
import subprocess
import sys

PROGRAMS = ["prepare", "shock", "sweep", "analyze", "continue_dump", "compare_dumps", "settle_channel", "chain1d"]
COLUMN = 30  # CLI11's column for the descriptions


def parse_help(text):
    """(description, [(group, [(flag, value, default, what)])])"""
    lines = text.splitlines()
    usage = next(i for i, l in enumerate(lines) if l.startswith("Usage:"))
    description = " ".join(l.strip() for l in lines[:usage] if l.strip())
    groups, current, i = [], None, usage + 1
    while i < len(lines):
        line = lines[i]
        i += 1
        if not line.strip():
            continue
        if not line.startswith(" ") and line.endswith(":"):
            current = (line[:-1], [])
            groups.append(current)
            continue
        if not line.startswith("  ") or line[2] == " ":  # an option, or a positional argument
            raise ValueError(f"unexpected --help line: {line!r}")
        following = lines[i] if i < len(lines) else ""
        if following.startswith(" " * COLUMN) and following.strip():  # a long head: the description below it
            head, what = line.strip(), following.strip()
            i += 1
        else:
            head, what = line[:COLUMN].strip(), line[COLUMN:].strip()
        flag, _, value = head.partition(" ")
        default = ""
        m = re.match(r"^(.*?)=([^=\]]*)$", value)
        if m:
            value, default = m.group(1), m.group(2)
        current[1].append((flag, value, default, what))
    return description, groups


def cell(text):
    return text.replace("|", "\\|") if text else ""


def tables(bin_dir, source):
    out = ["# The programs' options", "",
           "Generated from each program's `--help` by `scripts/docs/option_tables.py`; the test",
           "`docs_options_current` fails when this file and the programs disagree, so regenerate it",
           "after changing an option:", "",
           "```sh",
           "python3 scripts/docs/option_tables.py --bin build/examples --source . > docs/options.md",
           "```", "",
           "Every program also reads these from a TOML file (`--config FILE`, the keys are the",
           "option names without the dashes) and writes the ones it ran with (`--write-config",
           "FILE`; the channel programs write `DIR/run.toml` with every run). docs/programs.md",
           "explains the shared command line; examples/configs/ has worked configurations.", ""]
    for name in PROGRAMS:
        path = os.path.join(bin_dir, name)
        text = subprocess.run([path, "--help"], check=True, capture_output=True, text=True).stdout
        text = text.replace(os.path.realpath(source), "<source>")
        description, groups = parse_help(text)
        out += [f"## {name}", "", description, ""]
        for group, rows in groups:
            out += [f"### {name}: {group}", "", "| option | value | default | what it does |", "|---|---|---|---|"]
            for flag, value, default, what in rows:
                out.append(f"| `{cell(flag)}` | {cell(value)} | {cell(default)} | {cell(what)} |")
            out.append("")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="the folder with the built programs")
    ap.add_argument("--source", required=True, help="the project's source folder")
    ap.add_argument("--check", help="compare with this file instead of printing")
    a = ap.parse_args()
    text = tables(a.bin, a.source)
    if not a.check:
        sys.stdout.write(text + "\n")
        return 0
    with open(a.check) as f:
        old = f.read()
    if old == text + "\n":
        print(f"{a.check} agrees with the programs' --help")
        return 0
    sys.stdout.writelines(difflib.unified_diff(old.splitlines(True), (text + "\n").splitlines(True), a.check, "--help"))
    print(f"\n{a.check} differs from the programs' --help: regenerate it (see its first lines)")
    return 1


if __name__ == "__main__":
    sys.exit(main())
