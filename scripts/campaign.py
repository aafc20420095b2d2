#!/usr/bin/env python3
"""Mutation campaign of issue 13: mutated problem files, robot models and argument sets run
through `trajopt`, each checked for what must never happen.

    python3 scripts/campaign.py --seed 13 --problems 3000 --models 2000 --args 250

Every run runs at nice 10, one at a time per campaign process (several campaigns with other
seeds and work folders may run at once). A run fails the campaign when it panics (exit 101 or
"panicked"), dies of a signal, uses over 20 s of CPU time (user + system, both threads counted:
wall time on a shared 2-core VM measures the neighbours as much as trajopt) or is still running
after 120 s of wall time (killed as a hang), writes NaN/inf into an output,
leaves a `.tmp-` folder or file behind, or exits 2 with a message lacking a place
(`file:line:col`, a file path or a `--flag`) or a `hint:`. The counts are printed as JSON; the
failing cases are kept under the work folder (default /tmp/trajopt-campaign) for replay.

Model mutations reach the parser and builder, not just the mesh loader: each mutated model is
written beside a copy of its own folder (work/models/<stem>/, every entry of the original folder
symlinked in), so its relative mesh and include paths resolve as the original's do. `check` gets
the model's end-effector (the `ee` beside `model` in a shipped problem that uses it; models no problem uses get none) 3 times in 4, and no
`--ee` otherwise, so multi-leaf models get past "ambiguous end-effector" but the default is
still tried.
"""
import argparse, json, os, random, re, resource, shutil, signal, subprocess, sys, time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
EXE = REPO / "target/release/trajopt"
# A run fails the campaign past 20 s of CPU time (user + system, both threads counted): wall time
# on this shared 2-core VM measures the neighbours as much as trajopt. A run still going after
# WALL_LIMIT s of wall time is killed and counted as a hang.
CPU_LIMIT = 20
WALL_LIMIT = 120
EXTREMES = ["0", "-1", "1e308", "-1e308", "1e-300", "nan", "inf", "-inf", "1e9", "1e10",
            "9223372036854775807", "100000", "2", "0.5", "-0.0", "1e5", "3"]
OUTPUT_FLAGS = [[], ["--no-mcap"], ["--no-html"], ["--no-plots"], ["--no-mcap", "--no-html", "--no-plots"]]


def mutate_text(text, rng, numbers=True):
    """One to three random edits: a number replaced by an extreme, a line dropped or repeated,
    bytes flipped, a cut, an attribute or key duplicated."""
    for _ in range(rng.randint(1, 3)):
        kind = rng.random()
        if kind < 0.45 and numbers:
            spans = [m.span() for m in re.finditer(r"-?\d+(\.\d+)?(e-?\d+)?", text)]
            if spans:
                a, b = rng.choice(spans)
                text = text[:a] + rng.choice(EXTREMES) + text[b:]
        elif kind < 0.6:
            lines = text.split("\n")
            i = rng.randrange(len(lines))
            del lines[i]
            text = "\n".join(lines)
        elif kind < 0.7:
            lines = text.split("\n")
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
            text = "\n".join(lines)
        elif kind < 0.8:
            b = bytearray(text.encode())
            for _ in range(rng.randint(1, 4)):
                b[rng.randrange(len(b))] = rng.randrange(256)
            text = b.decode("utf-8", "replace") if rng.random() < 0.5 else b.decode("latin-1")
        elif kind < 0.9:
            text = text[: rng.randrange(len(text))]
        else:
            lines = text.split("\n")
            i = rng.randrange(len(lines))
            j = rng.randrange(len(lines))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
    return text


def run(cmd, cwd, timeout=WALL_LIMIT):
    """Exit code, stdout, stderr, wall seconds and CPU seconds (user + system) of one run. One
    run at a time, so the children's usage before and after is this run's."""
    start, before = time.monotonic(), resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = lambda: (lambda after: after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)(
        resource.getrusage(resource.RUSAGE_CHILDREN))
    try:
        p = subprocess.run(["nice", "-n", "10", str(EXE)] + cmd, cwd=cwd, capture_output=True,
                           timeout=timeout)
        return p.returncode, p.stdout.decode("utf-8", "replace"), p.stderr.decode("utf-8", "replace"), time.monotonic() - start, cpu()
    except subprocess.TimeoutExpired:
        return "timeout", "", "", timeout, cpu()


NONFINITE = re.compile(r"\b(NaN|nan|inf|-inf|Infinity|null)\b")


def outputs_nonfinite(out):
    bad = []
    if not out.exists():
        return bad
    for f in out.rglob("*"):
        if f.suffix in (".csv", ".json") and f.is_file():
            text = f.read_text("utf-8", "replace")
            if f.name == "summary.json":
                # null is a schema value there (e.g. an absent limit); NaN/inf never are.
                if re.search(r"\b(NaN|Infinity|-Infinity)\b", text):
                    bad.append(str(f))
            elif NONFINITE.search(text):
                bad.append(str(f))
    return bad


def judge(kind, case, cmd, result, work, out, counts, failures):
    code, stdout, stderr, seconds, cpu = result
    problems = []
    if code == "timeout":
        problems.append(f"over {WALL_LIMIT} s wall (killed)")
    elif cpu > CPU_LIMIT:
        problems.append(f"over {CPU_LIMIT} s CPU ({cpu:.1f} s)")
    elif code < 0:
        problems.append(f"signal {-code}")
    elif code == 101 or "panicked" in stderr:
        problems.append("panic")
    elif code not in (0, 1, 2):
        problems.append(f"exit {code}")
    if code == 2:
        counts["exit2"] += 1
        if "hint:" not in stderr:
            problems.append("no hint")
        if not re.search(r"(\S+\.(toml|xml|urdf|mjcf|stl|obj|csv)\S*:|--[a-z]|/dev/|: )", stderr):
            problems.append("no place")
    bad = outputs_nonfinite(out)
    if bad:
        problems.append(f"non-finite in {bad}")
    leftovers = [p.name for p in out.parent.iterdir() if ".tmp-" in p.name or ".old-" in p.name] if out.parent.exists() else []
    if leftovers:
        problems.append(f"leftovers {leftovers}")
    counts["runs"] += 1
    counts[f"runs_{kind}"] = counts.get(f"runs_{kind}", 0) + 1
    counts[f"exit_{code}"] = counts.get(f"exit_{code}", 0) + 1
    counts["max_seconds"] = max(counts["max_seconds"], round(seconds, 2))
    counts["max_cpu_seconds"] = max(counts.get("max_cpu_seconds", 0.0), round(cpu, 2))
    for p in problems:
        key = p.split(" [")[0].split(" {")[0]
        counts["fail_" + key.split()[0]] = counts.get("fail_" + key.split()[0], 0) + 1
    if problems:
        keep = work / "failures" / f"{kind}-{case}"
        keep.mkdir(parents=True, exist_ok=True)
        for f in work.glob("case.*"):
            shutil.copy(f, keep)
        (keep / "report.txt").write_text(f"{cmd}\n{problems}\n--- stderr\n{stderr[-3000:]}\n")
        failures.append((kind, case, problems))
    # The counts so far, after every run: a campaign stopped early still says what it ran.
    (work / "counts.json").write_text(json.dumps(dict(counts, failures=len(failures)), sort_keys=True))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--problems", type=int, default=3000)
    ap.add_argument("--models", type=int, default=2000)
    ap.add_argument("--args", type=int, default=250)
    ap.add_argument("--work", default="/tmp/trajopt-campaign")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = Path(a.work)
    shutil.rmtree(work, ignore_errors=True)
    (work / "results").mkdir(parents=True)
    for link in ["robots", "tests"]:
        os.symlink(REPO / link, work / link)
    problems = sorted((REPO / "problems").glob("*.toml"))
    models = sorted((REPO / "robots").glob("*.xml")) + sorted((REPO / "tests/fixtures/urdf").glob("*.urdf"))
    counts = {"runs": 0, "exit2": 0, "max_seconds": 0.0}
    failures = []
    out = work / "results" / "run"
    for i in range(a.problems):
        base = rng.choice(problems).read_text()
        text = mutate_text(base, rng)
        (work / "problems").mkdir(exist_ok=True)
        path = work / "problems" / "case.toml"
        path.write_bytes(text.encode("utf-8", "surrogateescape"))
        shutil.copy(path, work / "case.toml")
        cmd = ["solve", "problems/case.toml", "-o", str(out), "--quiet"] + rng.choice(OUTPUT_FLAGS)
        judge("problem", i, cmd, run(cmd, work), work, out, counts, failures)
    ees = model_ees(problems)
    for i in range(a.models):
        src = rng.choice(models)
        text = mutate_text(src.read_text(), rng)
        path = model_folder(work, src) / ("case" + src.suffix)
        path.write_text(text, errors="surrogateescape")
        cmd = ["check", str(path)]
        ee = ees.get(src.resolve())
        if ee and rng.random() < 0.75:
            cmd += ["--ee", ee]
        judge("model", i, cmd, run(cmd, work), work, out, counts, failures)
    ref = str(REPO / "problems/fr3v2_pick_place.toml")
    for i in range(a.args):
        cmd = random_args(rng, ref, str(out))
        judge("args", i, cmd, run(cmd, work), work, out, counts, failures)
        if cmd[0] == "sweep":
            # A sweep leaves run-NNN folders, which a later solve rightly refuses to replace.
            shutil.rmtree(out, ignore_errors=True)
    counts["failures"] = len(failures)
    print(json.dumps(counts, indent=1, sort_keys=True))
    for f in failures[:40]:
        print(f, file=sys.stderr)


def model_ees(problems):
    """The end-effector each shipped problem names for its robot, by the model's resolved path."""
    ees = {}
    for p in problems:
        text = p.read_text()
        robot = re.search(r'^model\s*=\s*"([^"]+)"', text, re.M)
        ee = re.search(r'^ee\s*=\s*"([^"]+)"', text, re.M)
        if robot and ee:
            ees.setdefault((p.parent / robot.group(1)).resolve(), ee.group(1))
    return ees


def model_folder(work, src):
    """work/models/<stem>/: every entry of the model's folder linked in, so relative paths resolve."""
    folder = work / "models" / src.stem
    if not folder.exists():
        folder.mkdir(parents=True)
        for entry in src.parent.iterdir():
            os.symlink(entry.resolve(), folder / entry.name)
    return folder


def random_args(rng, ref, out):
    nums = ["0", "1", "-1", "1e9", "abc", "", "2,4", "0,2", "18446744073709551616", "3"]
    choice = rng.randrange(6)
    if choice == 0:
        return ["bench", ref, "--runs", rng.choice(nums[:5] + ["1"]), "--nodes-per-segment", rng.choice(nums)]
    if choice == 1:
        key = rng.choice(["waypoints.1.tolerance", "grid.nodes_per_segment", "scp.scan_points", "obstacles.0.radius", "time.max", "nope.key", ""])
        vals = rng.choice(["0.01,0.02", "1,,2", "", "1e308", "2;3", "[1,2,3];[0,0,0]"])
        extra = ["--grid", f"{key}={vals}"] if rng.random() < 0.5 else ["--grid", f"{key}=0.01", "--grid", f"{key}=0.02"]
        return ["sweep", ref, "-o", out, "-j", "1", "--no-html"] + extra
    if choice == 2:
        return ["fk", "robots/fr3v2.xml", "--q", rng.choice(["0,0,0,0,0,0,0", "1e308,0,0,0,0,0,0", "nan", "", "0,0"])]
    if choice == 3:
        return ["check", rng.choice(["robots/fr3v2.xml", "/dev/zero", "/dev/urandom", "/nonexistent.xml", ".", "robots"])]
    if choice == 4:
        key = rng.choice(["waypoints.0.tolerance", "grid.nodes_per_segment", "output.sample_period", "scp.interior_samples", "scp.quadrature_points", "limits.qd_max", "waypoints.9.position", "time.max", "x"])
        return ["solve", ref, "-o", out, "--quiet", "--no-mcap", "--set", f"{key}={rng.choice(EXTREMES + ['[1e308,0,0]', 'abc', ''])}"]
    return ["solve", rng.choice([ref, "/dev/zero", "/nonexistent.toml", "."]), "-o", out, "--quiet", "--no-html"]


if __name__ == "__main__":
    main()
