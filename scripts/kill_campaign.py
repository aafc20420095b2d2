#!/usr/bin/env python3
"""Random kills over a results folder holding an earlier run (issue 13):

    python3 scripts/kill_campaign.py --seed 13 --kills 200

The folder first holds a complete run A (with MCAP, a different waypoint tolerance); each round
starts run B (`--no-mcap`) into it, kills it with SIGKILL or SIGINT after a random delay, and
checks that the folder then holds exactly A or exactly B (its set of files and the bytes of
trajectory.csv and nodes.csv), then that one more run leaves no `.tmp-`/`.old-` sibling behind.
"""
import argparse, hashlib, json, random, shutil, signal, subprocess, time
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
EXE = str(REPO / "target/release/trajopt")
P = str(REPO / "problems/fr3v2_pick_place.toml")
A = ["solve", P, "--quiet", "--no-html", "--set", "waypoints.1.tolerance=0.02"]
B = ["solve", P, "--quiet", "--no-html", "--no-mcap"]


def fingerprint(folder):
    if not folder.is_dir():
        return None
    files = sorted(str(p.relative_to(folder)) for p in folder.rglob("*") if p.is_file())
    digest = {f: hashlib.sha256((folder / f).read_bytes()).hexdigest()
              for f in ("trajectory.csv", "nodes.csv") if (folder / f).exists()}
    return json.dumps([files, digest])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=13)
    ap.add_argument("--kills", type=int, default=200)
    ap.add_argument("--work", default="/tmp/trajopt-kills")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = Path(a.work)
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir()
    out = work / "run"
    subprocess.run([EXE] + B + ["-o", str(out)], check=False)
    fb = fingerprint(out)
    subprocess.run([EXE] + A + ["-o", str(out)], check=False)
    fa = fingerprint(out)
    assert fa and fb and fa != fb
    start = time.monotonic()
    subprocess.run([EXE] + B + ["-o", str(work / "timing")], check=False)
    duration = time.monotonic() - start
    shutil.rmtree(work / "timing")
    counts = {"kills": 0, "old_run": 0, "new_run": 0, "mixed_or_missing": 0, "finished_before_kill": 0,
              "leftovers_after_next_run": 0, "SIGKILL": 0, "SIGINT": 0, "run_seconds": round(duration, 3)}
    for i in range(a.kills):
        # Start from A each time, so that both outcomes stay distinguishable.
        if fingerprint(out) != fa:
            subprocess.run([EXE] + A + ["-o", str(out)], check=False)
        sig = rng.choice([signal.SIGKILL, signal.SIGINT])
        delay = rng.uniform(0, duration * 1.1)
        p = subprocess.Popen(["nice", "-n", "10", EXE] + B + ["-o", str(out)])
        time.sleep(delay)
        if p.poll() is None:
            p.send_signal(sig)
        else:
            counts["finished_before_kill"] += 1
        p.wait()
        counts["kills"] += 1
        counts[sig.name] += 1
        f = fingerprint(out)
        if f == fa:
            counts["old_run"] += 1
        elif f == fb:
            counts["new_run"] += 1
        else:
            counts["mixed_or_missing"] += 1
            print("round", i, sig.name, "delay", delay, "->", f)
        subprocess.run([EXE] + A + ["-o", str(out)], check=False)
        if any(".tmp-" in x.name or ".old-" in x.name for x in work.iterdir()):
            counts["leftovers_after_next_run"] += 1
    print(json.dumps(counts, indent=1))


if __name__ == "__main__":
    main()
