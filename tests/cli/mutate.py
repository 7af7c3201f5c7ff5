"""Mutation test of the scenario loader and the run (tests/cli/mutation_test.sh).

Takes every built-in scenario, applies deterministic mutations to its text (numbers replaced by
0, -1, +-1e300, nan, inf, huge integers and strings; keys deleted, duplicated and renamed; lists
emptied; lines and the file truncated) and checks that `cohort validate` on each, and a short
`cohort run` on some, ends with exit 0, 1 or 2; that a failure says so in one line starting with
"error:"; and that nothing completes with a non-finite number in its outputs. Never a signal, an
abort or a timeout.

usage: mutate.py COHORT SCENARIO_DIR WORK_DIR
"""

import concurrent.futures
import json
import math
import os
import random
import re
import subprocess
import sys

COHORT, SCENARIOS, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
VALIDATES_PER_SCENARIO = 34
RUNS_PER_SCENARIO = 3
TIMEOUT_S = 30

NUMBER = re.compile(r"(?<![\w.\"'-])[-+]?\d+(\.\d*)?([eE][-+]?\d+)?(?![\w.\"'])")
KEY = re.compile(r"^(\s*(?:- )?)([A-Za-z_]\w*):", re.M)
FLOW_LIST = re.compile(r"\[[^\[\]]*\]")
REPLACEMENTS = ["0", "-1", "1e300", "-1e300", ".nan", ".inf", "-.inf", "99999999999999999999",
                "2147483648", "-2147483649", "4294967296", "abc", '"1"', "[1, 2]", "{a: 1}", "~",
                "1e-300", "-0.0"]
HUGE = ["1e300", "-1e300", "1e18", "1e308", "99999999999999999999", "2147483647"]


def mutations(text, rng):
    """Every kind of mutation, each at a position drawn from `rng`: (label, new text)."""
    lines = text.split("\n")
    numbers = list(NUMBER.finditer(text))
    keys = list(KEY.finditer(text))
    lists = list(FLOW_LIST.finditer(text))
    out = []
    for k in range(24):
        if not numbers:
            break
        m = rng.choice(numbers)
        # Half of them the magnitudes that overflow what is computed from them.
        r = rng.choice(HUGE if k % 2 == 0 else REPLACEMENTS)
        out.append((f"number@{m.start()}={r}", text[:m.start()] + r + text[m.end():]))
    for kind in ("delete", "duplicate", "rename"):
        for _ in range(2):
            if not keys:
                break
            m = rng.choice(keys)
            line = text.count("\n", 0, m.start())
            if kind == "delete":
                new = lines[:line] + lines[line + 1:]
            elif kind == "duplicate":
                new = lines[:line + 1] + [lines[line]] + lines[line + 1:]
            else:
                new = list(lines)
                new[line] = lines[line].replace(m.group(2) + ":", m.group(2) + "x:", 1)
            out.append((f"{kind}-key@{line + 1}", "\n".join(new)))
    for _ in range(2):
        if lists:
            m = rng.choice(lists)
            out.append((f"empty-list@{m.start()}", text[:m.start()] + "[]" + text[m.end():]))
    line = rng.randrange(len(lines))
    cut = list(lines)
    cut[line] = lines[line][: len(lines[line]) // 2]
    out.append((f"truncate-line@{line + 1}", "\n".join(cut)))
    out.append(("truncate-file", text[: rng.randrange(len(text))]))
    return out


def finite_json(value):
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(finite_json(v) for v in value.values())
    if isinstance(value, list):
        return all(finite_json(v) for v in value)
    return True


NON_FINITE = re.compile(r"(?<![A-Za-z_])(nan|-?inf)(?![A-Za-z_])", re.I)


def check(job):
    """Runs one case; returns (exit code or None, failure message or None)."""
    label, path, command, out_dir = job
    try:
        p = subprocess.run(command, capture_output=True, text=True, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, f"{label}: timed out after {TIMEOUT_S} s ({path})"
    return p.returncode, judge(label, path, out_dir, p)


def judge(label, path, out_dir, p):
    if p.returncode < 0 or p.returncode not in (0, 1, 2):
        return f"{label}: exit {p.returncode} ({path}); stderr: {p.stderr.strip()[:300]}"
    if p.returncode != 0:
        err = p.stderr.strip().split("\n")
        if len(err) != 1 or not err[0].startswith("error: "):
            return f"{label}: exit {p.returncode} without a one-line 'error: ...' ({path}): " \
                   f"{p.stderr.strip()[:300]!r}"
    if out_dir and p.returncode == 0:
        summary_path = os.path.join(out_dir, "summary.json")
        if not os.path.exists(summary_path):
            return f"{label}: run exited 0 but wrote no summary.json ({path})"
        with open(summary_path) as f:
            summary = json.load(f)
        if summary.get("status") == "completed":
            if not finite_json(summary):
                return f"{label}: completed with a non-finite number in summary.json ({path})"
            for name in ("metrics.csv", "trajectory.csv"):
                csv = os.path.join(out_dir, name)
                if os.path.exists(csv):
                    with open(csv) as f:
                        if NON_FINITE.search(f.read()):
                            return f"{label}: completed with nan/inf in {name} ({path})"
    return None


def main():
    os.makedirs(WORK, exist_ok=True)
    rng = random.Random(20261215)
    jobs = []
    for name in sorted(os.listdir(SCENARIOS)):
        if not name.endswith(".yaml"):
            continue
        with open(os.path.join(SCENARIOS, name)) as f:
            text = f.read()
        cases = mutations(text, rng)
        rng.shuffle(cases)
        for k, (label, mutated) in enumerate(cases[:VALIDATES_PER_SCENARIO]):
            path = os.path.join(WORK, f"{name[:-5]}-{k}.yaml")
            with open(path, "w") as f:
                f.write(mutated)
            jobs.append((f"validate {name} {label}", path, [COHORT, "validate", path], None))
            if k < RUNS_PER_SCENARIO:
                out_dir = os.path.join(WORK, f"out-{name[:-5]}-{k}")
                command = [COHORT, "run", path, "--quiet", "--no-replay", "--out", out_dir,
                           "--set", "duration=0.1", "--set", "dt=0.02"]
                jobs.append((f"run {name} {label}", path, command, out_dir))
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(check, jobs))
    failures = [f for _, f in results if f]
    for f in failures:
        print("FAIL:", f)
    codes = {}
    for code, _ in results:
        codes[code] = codes.get(code, 0) + 1
    print("exit codes:", ", ".join(f"{c}: {n}" for c, n in sorted(codes.items(), key=str)))
    print(f"{len(jobs) - len(failures)} passed, {len(failures)} failed ({len(jobs)} cases)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
