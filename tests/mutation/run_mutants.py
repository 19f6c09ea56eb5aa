#!/usr/bin/env python3
"""Applies the faults of mutants.txt one at a time and reports which ones the tests kill.

Each mutant replaces one exact text of one source file, rebuilds its targets incrementally in a
build directory of its own (never build/), runs the fast tests named for it (ctest -R, with a
timeout) and restores the file, also when the run is interrupted. A mutant is "killed" when a test
fails, "survived" when they all pass, "build-failed" when it does not compile (left out of the
score). The report (markdown, with its rows as JSON beside it) lists every mutant and the score,
killed / (killed + survived); a run of some mutants (--only) updates their rows.

  python3 tests/mutation/run_mutants.py [--build-dir DIR] [--list FILE] [--report FILE]
                                        [--only NAME,...] [--timeout S] [--check]
"""
import argparse
import fcntl
import json
import os
import re
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
FIELDS = ("name", "file", "find", "replace", "tests", "targets", "why")


def parse_list(path):
    """Blocks of `key: value` lines separated by blank lines; `#` lines are comments.
    A value continues on lines that start with two spaces (code spanning lines)."""
    mutants, block, key, problems = [], {}, None, []
    with open(path, encoding="utf-8") as f:
        lines = f.read().split("\n")
    for n, line in enumerate(lines + [""], 1):
        if line.startswith("#"):
            continue
        if not line.strip():
            if block:
                missing = [k for k in FIELDS if k not in block]
                if missing:
                    problems.append(f"{path}:{n}: mutant '{block.get('name', '?')}' lacks "
                                    + ", ".join(missing))
                mutants.append(block)
            block, key = {}, None
            continue
        if line.startswith("  ") and key:
            block[key] += "\n" + line[2:]
            continue
        m = re.match(r"([a-z]+): ?(.*)$", line)
        if not m or m.group(1) not in FIELDS:
            problems.append(f"{path}:{n}: expected one of {', '.join(FIELDS)} as 'key: value'")
            continue
        key = m.group(1)
        block[key] = m.group(2)
    names = [m.get("name") for m in mutants]
    for name in set(names):
        if names.count(name) > 1:
            problems.append(f"{path}: mutant name '{name}' is used twice")
    return mutants, problems


class Restorer:
    """Holds the original text of the file being mutated and puts it back: after each mutant,
    on SIGINT/SIGTERM/SIGHUP, and at the next start if a run was killed outright (backup file)."""

    def __init__(self, backup):
        self.backup = backup
        self.path = None
        self.text = None

    def recover(self):
        if not os.path.exists(self.backup):
            return
        with open(self.backup, encoding="utf-8") as f:
            path = f.readline().rstrip("\n")
            text = f.read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        os.remove(self.backup)
        print(f"restored {path} from a run that was stopped before it could restore it")

    def hold(self, path, text):
        with open(self.backup, "w", encoding="utf-8") as f:
            f.write(path + "\n" + text)
        self.path, self.text = path, text

    def restore(self):
        if self.path is None:
            return
        with open(self.path, "w", encoding="utf-8") as f:
            f.write(self.text)
        if os.path.exists(self.backup):
            os.remove(self.backup)
        self.path = self.text = None


def run(cmd, timeout, log):
    """Runs cmd in a process group of its own, so a timeout stops its children too."""
    log.write("$ " + " ".join(cmd) + "\n")
    log.flush()
    p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        return p.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        return None
    except BaseException:
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        raise


def ctest(build, regex, timeout, log):
    """'pass', 'fail', 'none' (no test matched) or 'timeout' for the tests matching regex."""
    start = log.tell()
    code = run(["ctest", "--test-dir", build, "-R", regex, "-j2", "--stop-on-failure",
                "--timeout", str(timeout), "--output-on-failure"], timeout * 4 + 60, log)
    log.flush()
    with open(log.name, encoding="utf-8", errors="replace") as f:
        f.seek(start)
        out = f.read()
    if "No tests were found" in out:
        return "none"
    if code is None:
        return "timeout"
    return "pass" if code == 0 else "fail"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build-dir", default=os.path.join(SOURCE, "build-mutation"))
    ap.add_argument("--list", default=os.path.join(HERE, "mutants.txt"))
    ap.add_argument("--report", default=os.path.join(HERE, "report.md"))
    ap.add_argument("--only", default="", help="comma-separated mutant names")
    ap.add_argument("--timeout", type=int, default=120, help="per test, seconds")
    ap.add_argument("--check", action="store_true",
                    help="only check that every mutant's text occurs once; build nothing")
    args = ap.parse_args()

    mutants, problems = parse_list(args.list)
    if problems:
        sys.exit("\n".join(problems))
    if args.only:
        wanted = set(args.only.split(","))
        unknown = wanted - {m["name"] for m in mutants}
        if unknown:
            sys.exit(f"{args.list}: no mutant named " + ", ".join(sorted(unknown)))
        mutants = [m for m in mutants if m["name"] in wanted]


    # Every mutant applies to exactly one place, checked before anything is built.
    for m in mutants:
        path = os.path.join(SOURCE, m["file"])
        if not os.path.exists(path):
            sys.exit(f"{args.list}: mutant '{m['name']}': {m['file']} does not exist")
        count = open(path, encoding="utf-8").read().count(m["find"])
        if count != 1:
            sys.exit(f"{args.list}: mutant '{m['name']}': the text to find occurs {count} times "
                     f"in {m['file']} (needs exactly 1): {m['find']!r}")

    if args.check:
        print(f"{len(mutants)} mutants, each applies to exactly one place")
        return 0

    build = os.path.abspath(args.build_dir)
    if os.path.abspath(build) == os.path.join(SOURCE, "build"):
        sys.exit("--build-dir: build/ is the developer's; mutants build in a directory of their own")
    os.makedirs(build, exist_ok=True)
    # One run at a time per build directory: a second one would restore the first one's file.
    lock = open(os.path.join(build, "mutation.lock"), "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        sys.exit(f"another run_mutants.py is running in {build}")
    restorer = Restorer(os.path.join(build, "mutation-backup.txt"))
    restorer.recover()

    def stop(signum, _frame):
        restorer.restore()
        sys.exit(f"stopped by signal {signum}; {restorer.backup} is gone, the sources are as before")

    for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, stop)

    log = open(os.path.join(build, "mutation.log"), "w", encoding="utf-8")
    if not os.path.exists(os.path.join(build, "build.ninja")):
        if run(["cmake", "-S", SOURCE, "-B", build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"], 600, log) != 0:
            sys.exit(f"cmake failed; see {log.name}")
    targets = sorted({t for m in mutants for t in m["targets"].split()})
    print(f"building {' '.join(targets)} in {build}", flush=True)
    if run(["cmake", "--build", build, "-j2", "--target"] + targets, 7200, log) != 0:
        sys.exit(f"the unmutated build failed; see {log.name}")
    # The tests must pass unmutated, or a failure would say nothing about the mutant.
    for regex in sorted({m["tests"] for m in mutants}):
        r = ctest(build, regex, args.timeout, log)
        if r != "pass":
            sys.exit(f"unmutated, the tests '{regex}' give '{r}'; see {log.name}")

    # A run of some mutants (--only) updates their rows of the last run's results; every
    # mutant's row is saved as soon as it is known, so a run cut short keeps what it found.
    saved = os.path.splitext(args.report)[0] + ".json"
    rows = {}
    if args.only and os.path.exists(saved):
        with open(saved, encoding="utf-8") as f:
            rows = {r["name"]: r for r in json.load(f)}
    order = [m["name"] for m in parse_list(args.list)[0]]
    score = (0, 0, 0)
    for i, m in enumerate(mutants, 1):
        path = os.path.join(SOURCE, m["file"])
        original = open(path, encoding="utf-8").read()
        t0 = time.time()
        restorer.hold(path, original)
        try:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original.replace(m["find"], m["replace"], 1))
            log.write(f"\n=== mutant {m['name']}: {m['file']}\n")
            code = run(["cmake", "--build", build, "-j2", "--target"] + m["targets"].split(), 1800,
                       log)
            if code != 0:
                outcome = "build-failed"
            else:
                r = ctest(build, m["tests"], args.timeout, log)
                outcome = {"fail": "killed", "timeout": "killed", "pass": "survived",
                           "none": "no-tests"}[r]
        finally:
            restorer.restore()
        seconds = time.time() - t0
        rows[m["name"]] = {"name": m["name"], "file": m["file"], "why": m["why"], "tests": m["tests"],
                           "outcome": outcome, "seconds": round(seconds),
                           "when": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
        score = write_report(args.report, saved, [rows[n] for n in order if n in rows])
        print(f"[{i}/{len(mutants)}] {m['name']}: {outcome} ({seconds:.0f} s)", flush=True)

    # The restored sources, rebuilt, so the directory is left as the tree is.
    run(["cmake", "--build", build, "-j2", "--target"] + targets, 7200, log)
    killed, scored, survived = score
    print(f"score {killed}/{scored} = {100.0 * killed / max(scored, 1):.1f}%; report in {args.report}")
    return 0 if scored and survived == 0 else 1


def write_report(report, saved, rows):
    """The rows as JSON and as a markdown table with the score; returns (killed, scored, survived)."""
    with open(saved, "w", encoding="utf-8") as f:
        json.dump(rows, f, indent=1)
    count = lambda outcome: sum(1 for r in rows if r["outcome"] == outcome)
    killed, survived = count("killed"), count("survived")
    scored = killed + survived
    score = 100.0 * killed / scored if scored else 0.0
    with open(report, "w", encoding="utf-8") as f:
        f.write("# Mutation report\n\n")
        f.write(f"`python3 tests/mutation/run_mutants.py`: {len(rows)} mutants, {killed} killed, "
                f"{survived} survived, {count('build-failed')} did not build, "
                f"{count('no-tests')} matched no test; score {killed}/{scored} = {score:.1f}%.\n\n")
        f.write("| mutant | file | fault | tests | outcome | s | run |\n|---|---|---|---|---|---|---|\n")
        for r in rows:
            tests = r["tests"].replace("|", "\\|")  # a table cell's | would end the cell
            f.write(f"| {r['name']} | `{r['file']}` | {r['why']} | `{tests}` | {r['outcome']} "
                    f"| {r['seconds']} | {r['when']} |\n")
    return killed, scored, survived


if __name__ == "__main__":
    sys.exit(main())
