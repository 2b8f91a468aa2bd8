#!/usr/bin/env python3
"""Mutation check: breaks one behaviour at a time and runs the tests that claim it.

Reads tools/mutate/mutations.txt (see its header), and for each mutation: replaces one exact line
fragment in one file (it must occur exactly once), rebuilds when the file is not a shader (shaders
compile at run time), runs `ctest -R <tests>` on the release build, and puts the file back. A mutation
is *caught* when those tests fail and *survived* when they pass; one that does not build tests
nothing and is *invalid*. Prints one line a mutation and a summary; exits 1 unless every mutation
was caught.

    python3 tools/mutate/mutate.py [--build build/release] [--only ID[,ID...]] [--list]

The checkout must be clean in the files it mutates; each file is restored even on Ctrl-C, and the
build is brought back to the clean tree at the end. Not part of CI (about 5 minutes on 2 cores):
run it on demand (README, Tests).
"""
import argparse
import os
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def parse(path):
    """Blocks of `key: value` lines separated by blank lines; `#` lines are comments."""
    mutations, block, line_no = [], {}, 0
    with open(path, encoding="utf-8") as f:
        for line_no, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if line.startswith("#"):
                continue
            if not line.strip():
                if block:
                    mutations.append(block)
                    block = {}
                continue
            key, sep, value = line.partition(": ")
            if not sep or key not in ("id", "what", "file", "from", "to", "tests"):
                sys.exit(f"{path}:{line_no}:1: error: expected 'id|what|file|from|to|tests: value', found {line!r}")
            if key in block:
                sys.exit(f"{path}:{line_no}:1: error: '{key}' twice in one mutation")
            block[key] = value
            block.setdefault("line", line_no)
    if block:
        mutations.append(block)
    for m in mutations:
        missing = [k for k in ("id", "what", "file", "from", "to", "tests") if k not in m]
        if missing:
            sys.exit(f"{path}:{m['line']}:1: error: mutation without {', '.join(missing)}")
    ids = [m["id"] for m in mutations]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        sys.exit(f"{path}: error: ids used twice: {', '.join(sorted(dup))}")
    return mutations


def run(cmd, log, timeout=None, env=None):
    with open(log, "ab") as out:
        out.write(("$ " + " ".join(cmd) + "\n").encode())
        out.flush()
        try:
            return subprocess.run(cmd, cwd=ROOT, stdout=out, stderr=subprocess.STDOUT, timeout=timeout,
                                  env=env).returncode
        except subprocess.TimeoutExpired:
            out.write(b"timed out\n")
            return 124


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--list-file", default=os.path.join(ROOT, "tools", "mutate", "mutations.txt"))
    ap.add_argument("--only", default="")
    ap.add_argument("--list", action="store_true", help="print the mutations and exit")
    args = ap.parse_args()
    mutations = parse(args.list_file)
    if args.only:
        wanted = set(args.only.split(","))
        mutations = [m for m in mutations if m["id"] in wanted]
    if args.list:
        for m in mutations:
            print(f"{m['id']:<28} {m['file']:<44} {m['what']}")
        return 0
    build = os.path.join(ROOT, args.build)
    log = os.path.join(build, "mutate.log")
    open(log, "w").close()
    env = dict(os.environ, SHROUD_SHADER_CACHE=os.path.join(build, "mutate-spirv-cache"))
    for m in mutations:
        path = os.path.join(ROOT, m["file"])
        if subprocess.run(["git", "diff", "--quiet", "--", m["file"]], cwd=ROOT).returncode != 0:
            sys.exit(f"mutate: {m['file']} has local changes; commit or stash them first")
        text = open(path, encoding="utf-8").read()
        if text.count(m["from"]) != 1:
            sys.exit(f"mutate: {m['id']}: the fragment occurs {text.count(m['from'])} times in {m['file']}, "
                     f"not once: {m['from']!r}")
    results = []
    dirty = False  # the binaries hold a C++ mutation that has been undone in the source since
    print(f"{len(mutations)} mutations; log in {os.path.relpath(log, ROOT)}", flush=True)
    for m in mutations:
        path = os.path.join(ROOT, m["file"])
        original = open(path, encoding="utf-8").read()
        start = time.time()
        shader = m["file"].startswith("shaders/")
        if shader and dirty:
            # A shader mutation must run against the clean binaries.
            run(["cmake", "--build", build, "-j2"], log)
            dirty = False
        try:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original.replace(m["from"], m["to"], 1))
            with open(log, "a") as out:
                out.write(f"\n=== {m['id']}: {m['what']}\n")
            if not shader:
                dirty = True
                if run(["cmake", "--build", build, "-j2"], log) != 0:
                    results.append((m, "INVALID (no build)", time.time() - start))
                    print(f"{m['id']:<28} INVALID (no build): the mutation does not compile", flush=True)
                    continue
            rc = run(["ctest", "--test-dir", build, "-R", m["tests"], "--timeout", "600", "-j2"], log,
                     env=env)
            listed = subprocess.run(["ctest", "--test-dir", build, "-N", "-R", m["tests"]], cwd=ROOT,
                                    capture_output=True, text=True).stdout
            if "Total Tests: 0" in listed:
                verdict = "NO TESTS MATCH"
            else:
                verdict = "caught" if rc != 0 else "SURVIVED"
        finally:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original)
        results.append((m, verdict, time.time() - start))
        print(f"{m['id']:<28} {verdict:<16} {time.time() - start:6.0f} s  {m['what']}", flush=True)
    if dirty:
        print("rebuilding the clean tree...", flush=True)
        run(["cmake", "--build", build, "-j2"], log)
    caught = sum(1 for _, v, _ in results if v == "caught")
    print(f"\n{caught} of {len(results)} mutations caught by the tests that claim them")
    for m, v, _ in results:
        if v != "caught":
            print(f"  {v}: {m['id']} ({m['file']}): {m['what']}; tests {m['tests']}")
    return 0 if caught == len(results) else 1


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        # The file under mutation was restored on the way out; the binaries may still hold it.
        sys.exit("mutate: interrupted; rebuild (cmake --build build/release) before trusting the binaries")
