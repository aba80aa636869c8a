#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Runs the reader fuzzers built in BUILD (scripts/fuzz configures and builds them first).

For each target: seeds are made from the bundled meshes and two of the shared corpus (small
patches of them, in every encoding the target reads), hand-written variants, and the
regression corpus tests/data/hostile/<target>/; libFuzzer runs in fork mode for the given
minutes, so that one finding does not end the run, with -rss_limit_mb=256 -timeout=1 (an
input past 1 s or 256 MB is a finding); the corpus grows in BUILD/corpus/<target>/. Every
artifact (crash, timeout, oom, leak) is replayed once, grouped by what went wrong, and the
smallest of each group is copied into tests/data/hostile/<target>/ unless --no-copy.
Standard library only.
"""

import argparse
import hashlib
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "tools"))
import convert_mesh  # noqa: E402

# target -> (encodings of its seeds, its dictionary, the extension of a reproducing file)
TARGETS = {
    "off_ascii": (("off",), "off.dict", ".off"),
    "off_binary": (("off-binary",), "off_binary.dict", ".off"),
    "obj": (("obj",), "obj.dict", ".obj"),
    "ply": (("ply-ascii", "ply-le", "ply-be"), "ply.dict", ".ply"),
    "stl": (("stl-ascii", "stl-binary"), "stl.dict", ".stl"),
}
OFF_BINARY_LINE = b"OFF BINARY\n"  # fuzz_off_binary prepends it to every input
PATCH_FACES = (4, 32, 200)
ARTIFACT_KINDS = ("crash", "timeout", "oom", "leak")

# Hand-written seeds for what the writers do not produce: colours, normals, texture corners,
# comments, relative references, extra properties.
EXTRA_SEEDS = {
    "off_ascii": [
        b"COFF\n4 4 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n0 0 1 9 9 9 255\n"
        b"3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
        b"# comment\nNOFF\n4 2 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n"
        b"3 0 1 2 0.5 0.5 0.5\n3 0 2 3\n",
        b"OFF 4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
    ],
    "obj": [
        b"# cube corner\nmtllib a.mtl\no piece\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1 1.0\nvt 0 0\n"
        b"vt 1 0\nvt 0 1\nvn 0 0 1\ng side\nusemtl m\ns off\nf 1/1/1 3/3/1 2/2/1\nf 1//1 2//1 4//1\n"
        b"f -4/-3 -1/-2 -2/-1\nf 2 3 4\nl 1 2\np 3\n",
    ],
    "ply": [
        b"ply\nformat ascii 1.0\ncomment extra properties\nobj_info x\nelement vertex 4\n"
        b"property double x\nproperty double y\nproperty double z\nproperty float nx\n"
        b"property float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\n"
        b"property uchar blue\nelement face 2\nproperty list uchar uint vertex_index\n"
        b"property uchar flags\nelement edge 1\nproperty int vertex1\nproperty int vertex2\n"
        b"end_header\n0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n1 1 0 0 0 1 0 0 255\n"
        b"0 1 0 0 0 1 9 9 9\n3 0 1 2 7\n3 0 2 3 7\n0 1\n",
    ],
    "stl": [
        b"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
        b"endloop\nendfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\n"
        b"vertex 0 1 0\nendloop\nendfacet\nendsolid a\n",
    ],
}


# Meshes of the shared corpus (GICS_DATA, ../shared/data when present) whose number formats and
# face orders differ from the bundled ones; patches of them join the seeds.
SHARED_MESHES = ("single/aimatshape/fertility.off", "single/aimatshape/rocker-arm.obj")


def bundled_meshes():
    """The OFF and OBJ meshes in the repository (resources/) and a few of the shared corpus."""
    # Tracked meshes outside tests/ (the hostile corpus is seeded on its own, as it is).
    listed = subprocess.run(["git", "ls-files", "*.off", "*.obj"], cwd=ROOT, capture_output=True,
                            text=True, check=False).stdout.split()
    paths = ([ROOT / p for p in listed if not p.startswith("tests/")]
             or sorted((ROOT / "resources" / "meshes").glob("*.o[fb][fj]")))
    data = pathlib.Path(os.environ.get("GICS_DATA", ROOT.parent / "shared" / "data"))
    paths += [data / p for p in SHARED_MESHES if (data / p).is_file()]
    return {p.stem: convert_mesh.read_mesh(p) for p in paths if p.suffix in (".off", ".obj")}


def make_seeds(target, seeds_dir, meshes, hostile_dir):
    """Writes the target's seeds into seeds_dir (emptied first); returns their count."""
    shutil.rmtree(seeds_dir, ignore_errors=True)
    seeds_dir.mkdir(parents=True)
    encodings, _, _ = TARGETS[target]
    pieces = dict(convert_mesh.builtin_meshes())
    for name, (points, faces) in meshes.items():
        for count in PATCH_FACES:
            pieces[f"{name}_{count}"] = convert_mesh.patch(points, faces, count)
    blobs = []
    for fmt in encodings:
        for name, (points, faces) in sorted(pieces.items()):
            blobs.append((f"{name}_{fmt}", convert_mesh.encode(fmt, points, faces)))
    blobs += [(f"extra_{i}", data) for i, data in enumerate(EXTRA_SEEDS.get(target, []))]
    for path in sorted((hostile_dir / target).glob("*")) if (hostile_dir / target).is_dir() else []:
        if path.is_file():
            blobs.append((f"hostile_{path.stem}", path.read_bytes()))
    for name, data in blobs:
        if target == "off_binary" and data.startswith(OFF_BINARY_LINE):
            data = data[len(OFF_BINARY_LINE):]
        (seeds_dir / name).write_bytes(data)
    return len(blobs)


def last_status(log_text):
    """The last fork-mode status line: runs, cov, ft, corp, seconds."""
    found = re.findall(r"#(\d+): cov: (\d+) ft: (\d+) corp: (\d+) exec/s:? (\d+) "
                       r"oom/timeout/crash: (\d+)/(\d+)/(\d+) time: (\d+)s", log_text)
    if not found:
        return None
    runs, cov, ft, corp, _, ooms, timeouts, crashes, seconds = map(int, found[-1])
    return {"runs": runs, "cov": cov, "ft": ft, "corp": corp, "seconds": seconds,
            "ooms": ooms, "timeouts": timeouts, "crashes": crashes}


def fuzzer_env():
    env = dict(os.environ)
    # A small quarantine keeps ASan's resident memory far below -rss_limit_mb.
    env.setdefault("ASAN_OPTIONS", "quarantine_size_mb=16:malloc_context_size=20")
    env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1")
    return env


def replay(binary, artifact):
    """Runs one artifact through the target; returns (reproduced, what went wrong where)."""
    try:
        text = subprocess.run([str(binary), "-timeout=1", "-rss_limit_mb=256", str(artifact)],
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              errors="replace", timeout=60, env=fuzzer_env()).stdout
    except subprocess.TimeoutExpired:
        return True, "replay hung past 60 s"
    what = None
    for pattern in (r"(terminate called after throwing an instance of '[^']*')",
                    r"SUMMARY: (\w+Sanitizer: [\w-]+)", r"ERROR: libFuzzer: ([\w -]+?)(?: \(|$| after)"):
        m = re.search(pattern, text, re.MULTILINE)
        if m:
            what = m.group(1).strip()
            break
    if what is None:
        return False, "not reproduced"
    frames = re.findall(r"#\d+ 0x[0-9a-f]+ in (.+?) (/\S+?:\d+)", text)
    ours = [f"{fn.split('(')[0]} ({loc.replace(str(ROOT) + '/', '')})" for fn, loc in frames
            if "gics" in fn or "OpenMesh" in fn]
    where = ours[0] if ours else (frames[0][0].split("(")[0] if frames else "?")
    location = re.search(r"SUMMARY: \w+Sanitizer: [\w-]+ (\S+)", text)
    if location and location.group(1).startswith(str(ROOT)):
        where = location.group(1).replace(str(ROOT) + "/", "")
    return True, f"{what} at {where}"


def minimize(binary, artifact, key, seconds):
    """A smaller input with the same replayed report (libFuzzer's -minimize_crash), or None."""
    out = artifact.with_name(artifact.name + ".min")
    subprocess.run([str(binary), "-minimize_crash=1", f"-max_total_time={seconds}", "-timeout=1",
                    "-rss_limit_mb=256", f"-exact_artifact_path={out}", str(artifact)],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=fuzzer_env(),
                   check=False, timeout=seconds + 60)
    if not out.exists() or out.stat().st_size >= artifact.stat().st_size:
        return None
    reproduced, min_key = replay(binary, out)
    return out if reproduced and min_key == key else None


def keep_findings(target, binary, artifacts_dir, hostile_dir, copy, minimize_seconds):
    """Groups the artifacts by replayed report; copies the smallest of each group."""
    _, _, ext = TARGETS[target]
    groups = {}
    not_reproduced = 0
    for artifact in sorted(artifacts_dir.glob("*")):
        kind = artifact.name.split("-")[0]
        if kind not in ARTIFACT_KINDS or artifact.stat().st_size == 0:
            continue  # an empty artifact: the job failed outside any input (a leak at its exit)
        reproduced, key = replay(binary, artifact)
        if not reproduced:
            not_reproduced += 1
            continue
        key = f"{kind}: {key}"
        if key not in groups or artifact.stat().st_size < groups[key][0].stat().st_size:
            groups[key] = (artifact, key.split(": ", 1)[1])
    kept = []
    folder = hostile_dir / target
    existing = {hashlib.sha1(p.read_bytes()).hexdigest(): p
                for p in folder.glob("*") if p.is_file()} if folder.is_dir() else {}
    for key, (artifact, report) in sorted(groups.items()):
        if minimize_seconds and artifact.stat().st_size > 256:
            artifact = minimize(binary, artifact, report, minimize_seconds) or artifact
        data = artifact.read_bytes()
        if target == "off_binary":
            data = OFF_BINARY_LINE + data
        digest = hashlib.sha1(data).hexdigest()
        kind = key.split(":")[0]
        dest = existing.get(digest, folder / f"fuzz-{kind}-{digest[:12]}{ext}")
        if copy and digest not in existing:
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes(data)
        kept.append((key, dest if copy or digest in existing else artifact, len(data)))
    return kept, not_reproduced


def exit_leak(binary, seeds_dir):
    """LeakSanitizer's report at the exit of a process that read one seed, or None: a leak that
    fork-mode jobs report when they end belongs to no input (its artifact is empty)."""
    for seed in sorted(seeds_dir.iterdir())[:1]:
        text = subprocess.run([str(binary), str(seed)], stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, errors="replace", timeout=60,
                              env=fuzzer_env()).stdout
        start = text.find("ERROR: LeakSanitizer")
        if start >= 0:
            report = text[start:]
            frames = re.findall(r"#\d+ 0x[0-9a-f]+ +(?:in )?(.+)", report)
            summary = re.search(r"SUMMARY: \w+Sanitizer: (.+)", report)
            return (f"{summary.group(1) if summary else 'leak'} when the process exits, allocated at "
                    + " <- ".join(re.sub(r" \(BuildId: \w+\)", "", f.strip()) for f in frames[:3]))
    return None


def kill_stuck_jobs(parent):
    """Kills fork-mode jobs of `parent` running 60 s past their -max_total_time; returns how
    many. A job can hang for good when libFuzzer's timeout alarm interrupts ASan's allocator and
    its handler allocates too (it deadlocks on the allocator's lock), which a loaded machine makes
    likely; the parent would wait for it forever."""
    killed = 0
    ticks = os.sysconf("SC_CLK_TCK")
    uptime = float(pathlib.Path("/proc/uptime").read_text().split()[0])
    for proc in pathlib.Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            if os.getpgid(int(proc.name)) != parent:
                continue
            args = (proc / "cmdline").read_bytes().split(b"\0")
            stat = (proc / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        limit = [a for a in args if a.startswith(b"-max_total_time=")]
        if not any(a.startswith(b"-stop_file=") for a in args) or not limit:
            continue
        seconds = uptime - int(stat[19]) / ticks  # field 22 of stat: start time in ticks
        if seconds > int(limit[-1].split(b"=")[1]) + 60:
            os.kill(int(proc.name), signal.SIGKILL)
            killed += 1
    return killed


def run_target(target, args, build, hostile_dir, meshes):
    binary = build / "tests" / "fuzz" / f"fuzz_{target}"
    if not binary.exists():
        sys.exit(f"fuzz: {binary} is missing (build the gics_fuzzers target)")
    seeds = build / "seeds" / target
    corpus = build / "corpus" / target
    artifacts = build / "artifacts" / target
    logs = build / "logs"
    n_seeds = make_seeds(target, seeds, meshes, hostile_dir)
    corpus.mkdir(parents=True, exist_ok=True)
    shutil.rmtree(artifacts, ignore_errors=True)
    artifacts.mkdir(parents=True)
    logs.mkdir(parents=True, exist_ok=True)
    _, dictionary, _ = TARGETS[target]
    command = [str(binary), "-fork=1", "-ignore_crashes=1", "-ignore_timeouts=1", "-ignore_ooms=1",
               f"-max_total_time={int(args.minutes * 60)}", "-rss_limit_mb=256", "-timeout=1",
               f"-max_len={args.max_len}", f"-dict={ROOT / 'tests' / 'fuzz' / dictionary}",
               f"-artifact_prefix={artifacts}/", "-close_fd_mask=3", "-print_final_stats=1",
               str(corpus), str(seeds)]
    log_path = logs / f"{target}.log"
    print(f"fuzz: {target}: {n_seeds} seeds, {args.minutes:g} min, log {log_path}", flush=True)
    started = time.monotonic()
    with open(log_path, "w") as log:
        fuzzer = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=fuzzer_env(),
                                  cwd=build, start_new_session=True)
        while fuzzer.poll() is None:
            time.sleep(5)
            stuck = kill_stuck_jobs(fuzzer.pid)
            if stuck:
                print(f"fuzz: {target}: killed {stuck} fork job(s) stuck past their time limit",
                      flush=True)
            if time.monotonic() - started > args.minutes * 60 + 300:
                os.killpg(fuzzer.pid, signal.SIGKILL)  # the parent itself is stuck
                fuzzer.wait()
    wall = time.monotonic() - started
    status = last_status(log_path.read_text(errors="replace")) or {}
    files = [p for p in corpus.iterdir() if p.is_file()]
    counts = {kind: len(list(artifacts.glob(f"{kind}-*"))) for kind in ARTIFACT_KINDS}
    leak = exit_leak(binary, seeds) if "ERROR: LeakSanitizer" in log_path.read_text(errors="replace") else None
    kept, not_reproduced = keep_findings(target, binary, artifacts, hostile_dir, not args.no_copy,
                                         args.minimize_seconds)
    seconds = status.get("seconds") or wall
    return {"target": target, "execs": status.get("runs", 0),
            "exec_s": status.get("runs", 0) / seconds if seconds else 0.0,
            "cov": status.get("cov", 0), "ft": status.get("ft", 0), "corpus": len(files),
            "corpus_kb": sum(p.stat().st_size for p in files) / 1024, "counts": counts,
            "kept": kept, "not_reproduced": not_reproduced, "wall": wall, "exit_leak": leak}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default=str(ROOT / "build-fuzz"), help="the GICS_BUILD_FUZZ build")
    parser.add_argument("--minutes", type=float, default=10.0, help="per target (default 10)")
    parser.add_argument("--target", action="append", choices=sorted(TARGETS),
                        help="run only this target (repeatable; default all)")
    parser.add_argument("--max-len", type=int, default=65536, help="largest input in bytes")
    parser.add_argument("--hostile", default=str(ROOT / "tests" / "data" / "hostile"),
                        help="the regression corpus findings are copied into")
    parser.add_argument("--no-copy", action="store_true", help="leave tests/data/hostile alone")
    parser.add_argument("--minimize-seconds", type=int, default=20,
                        help="libFuzzer minimisation of each finding over 256 bytes (0: none)")
    args = parser.parse_args()
    build = pathlib.Path(args.build).resolve()
    hostile_dir = pathlib.Path(args.hostile).resolve()
    meshes = bundled_meshes()
    results = [run_target(t, args, build, hostile_dir, meshes) for t in args.target or TARGETS]

    print("\n| target | executions | exec/s | coverage (cov/ft) | corpus files | corpus KiB "
          "| crash | timeout | oom | leak | distinct findings |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        c = r["counts"]
        print(f"| {r['target']} | {r['execs']} | {r['exec_s']:.0f} | {r['cov']}/{r['ft']} "
              f"| {r['corpus']} | {r['corpus_kb']:.0f} | {c['crash']} | {c['timeout']} | {c['oom']} "
              f"| {c['leak']} | {len(r['kept'])} |")
    any_finding = False
    for r in results:
        for key, path, size in r["kept"]:
            any_finding = True
            shown = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
            print(f"finding: {r['target']}: {key} ({size} bytes): {shown}")
        if r["exit_leak"]:
            any_finding = True
            print(f"finding: {r['target']}: {r['exit_leak']} (every fork job reports it; reproduce "
                  f"with build-fuzz/tests/fuzz/fuzz_{r['target']} on any seed)")
        if r["not_reproduced"]:
            print(f"note: {r['target']}: {r['not_reproduced']} artifacts did not reproduce on replay "
                  "(timeouts near the 1 s limit)")
    return 1 if any_finding else 0


if __name__ == "__main__":
    sys.exit(main())
