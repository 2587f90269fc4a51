#!/usr/bin/env python3
"""The soak test (ctest -L soak): for a bounded time, several runs, a sweep and a Python run
at once, each stopped at a seeded moment by SIGKILL, SIGTERM or SIGINT and resumed; every
run's result files must equal those of an uninterrupted run. Before them, signals at chosen
moments (a marker file tells when): amid identified_model's identification or plan through
the program, and while a Python learner is checked, constructed, asked for U or told Y.
Then one Python process runs the same scene again and again in-process: the memory it holds
after each (resident, with freed memory returned) must not grow; its peak (getrusage) is
printed beside it. Under the sanitizer build, every taskff that
exits by itself is checked by LeakSanitizer (a leak is a non-zero exit, and fails here).
What the repeated runs leave resident must stay flat after three warm-up runs.

  soak_test.py --tool build/taskff --source . [--python build/python] [--seconds 40] [--seed 1]

The seed (printed) replays the kill moments and signals: --seed N."""

import argparse
import os
import pathlib
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

RESULT_FILES = ["curve.csv", "heldout.csv", "heldout_curve.csv", "summary.json",
                "learner_state.json"]
SIGNALS = [signal.SIGKILL, signal.SIGTERM, signal.SIGINT]


def run_settings(*pairs):
    out = []
    for p in pairs:
        out += ["--set", p]
    return out


class Job:
    """One kind of work: how to start it into a folder, resume it, and what to compare."""

    def __init__(self, name, start, resume, files):
        self.name, self.start, self.resume, self.files = name, start, resume, files


def jobs(tool, source, python_path):
    scenes = source / "scenes"
    small = ("heldout.count=6", "output.checkpoint_every=5", "plant.noise=1e-4")
    papers = [tool, "run", str(scenes / "fig5.json"), "--no-plots", "--threads", "1",
              *run_settings("tasks.count=60", "heldout.at=[0,20,40]", *small)]
    probed = [tool, "run", str(scenes / "fig5_probe.json"), "--no-plots", "--threads", "1",
              *run_settings("tasks.count=16", "heldout.at=[0,8]", "heldout.refine=2", *small)]
    sweep = [tool, "sweep", str(scenes / "fig5_ls.json"), "--grid",
             "learner.options.rho=1e-7,1e-6", "--seeds", "1-2", "--jobs", "2",
             *run_settings("tasks.count=40", "heldout.count=4", "heldout.at=[20]",
                           "output.checkpoint_every=5")]
    made = [
        Job("papers", lambda out: papers + ["--out", out],
            lambda out: [tool, "run", "--resume", out, "--no-plots"], RESULT_FILES),
        Job("probed", lambda out: probed + ["--out", out],
            lambda out: [tool, "run", "--resume", out, "--no-plots"], RESULT_FILES + ["probes.csv"]),
        Job("sweep", lambda out: sweep + ["--out", out, "--cache", out + "_cache"],
            lambda out: [tool, "sweep", "--resume", out, "--jobs", "2"], ["sweep.csv"]),
    ]
    if python_path is not None:
        script = ("import sys, taskff; from taskff.examples import AffineRls; "
                  "s = taskff.load_scene(sys.argv[1], set={'tasks.count': 80, 'heldout.count': 6, "
                  "'heldout.at': [0, 40], 'output.checkpoint_every': 5}); "
                  "taskff.run(s, out=sys.argv[2], learner=AffineRls, plots=False, progress=False, "
                  "resume=sys.argv[3] == '1')")
        py = [sys.executable, "-c", script, str(scenes / "illustrative.json")]
        made.append(Job("python", lambda out: py + [out, "0"], lambda out: py + [out, "1"],
                        RESULT_FILES))
    return made


def env_with(python_path):
    env = dict(os.environ)
    if python_path is not None:
        env["PYTHONPATH"] = str(python_path)
    return env


def without_time(name, text):
    """sweep.csv's last column is a wall time."""
    if name != "sweep.csv":
        return text
    return "\n".join(line.rsplit(",", 1)[0] for line in text.splitlines())


def read_results(folder, files):
    out = {}
    for f in files:
        path = pathlib.Path(folder) / f
        out[f] = without_time(f, path.read_text()) if path.exists() else None
    return out


def finish(command, env, what):
    r = subprocess.run(command, env=env, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise SystemExit(f"soak: {what} failed (exit {r.returncode}):\n{r.stdout}{r.stderr}")


def soak_round(round_no, work, job_list, references, rng, env):
    """Every job at once, each stopped at its own seeded moment, then resumed."""
    started = []
    for job in job_list:
        out = str(work / f"{job.name}_{round_no}")
        delay, sig = rng.uniform(0.3, 2.5), rng.choice(SIGNALS)
        proc = subprocess.Popen(job.start(out), env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
        started.append((job, out, delay, sig, proc))
    t0 = time.monotonic()
    for job, out, delay, sig, proc in sorted(started, key=lambda s: s[2]):
        time.sleep(max(0.0, t0 + delay - time.monotonic()))
        if proc.poll() is None:
            proc.send_signal(sig)
    for job, out, delay, sig, proc in started:
        code = proc.wait(timeout=600)
        stderr = proc.stderr.read()
        allowed = {0, -signal.SIGKILL, 128 + sig, -sig}  # done first, killed, or stopped
        if job.name == "python" and sig != signal.SIGKILL:
            # taskff.run's stop is KeyboardInterrupt, whichever signal: Python then ends by
            # SIGINT (a signal before the run began ends it as its own default does).
            allowed |= {-signal.SIGINT, 130}
        if code not in allowed:
            raise SystemExit(f"soak: {job.name} stopped by {sig.name} after {delay:.2f} s exited "
                             f"{code} (not {sorted(allowed)}):\n{stderr}")
        if code != 0:
            # A run resumes from its checkpoint, a sweep from its plan (sweep.json); stopped
            # before either was written, it starts again.
            marker = "sweep.json" if job.name == "sweep" else "checkpoint.json"
            resumable = (pathlib.Path(out) / marker).exists()
            if resumable:
                finish(job.resume(out), env, f"{job.name} resumed after {sig.name}")
            else:  # stopped before its first checkpoint: started again
                shutil.rmtree(out, ignore_errors=True)
                finish(job.start(out), env, f"{job.name} started again")
        got = read_results(out, job.files)
        for f in job.files:
            if got[f] != references[job.name][f]:
                raise SystemExit(f"soak: round {round_no}: {job.name}'s {f} differs from the "
                                 f"uninterrupted run's after {sig.name} at {delay:.2f} s")
        print(f"round {round_no}: {job.name} stopped by {sig.name} at {delay:.2f} s "
              f"(exit {code}), resumed: the same files", flush=True)
        shutil.rmtree(out, ignore_errors=True)
        shutil.rmtree(out + "_cache", ignore_errors=True)


# A Python run of AffineRls (the python job's, its same files) that pauses once, at a chosen
# moment, after writing a marker file: the moment a signal is sent on purpose.
MOMENT_SCRIPT = """
import os, sys, time, taskff
from taskff.examples import AffineRls
scene_file, where, marker, out, resume = sys.argv[1:6]
calls = {}

def pause(at):
    calls[at] = calls.get(at, 0) + 1
    if where == f"{at}#{calls[at]}" and not os.path.exists(marker):
        open(marker, "w").close()
        time.sleep(1.0)

class Paused(AffineRls):
    def __init__(self, options, context):
        pause("init")
        super().__init__(options, context)
    def propose(self, p):
        pause("propose")
        return super().propose(p)
    def observe(self, p, u, y):
        pause("observe")
        return super().observe(p, u, y)

s = taskff.load_scene(scene_file, set=SETTINGS)
taskff.run(s, out=out, learner=Paused, plots=False, progress=False, resume=resume == "1")
"""

# The moments: the learner checked as the scene is made (Python's own handler), constructed
# as the run starts, asked for U and told Y (the run's handler) -- each by SIGINT and SIGTERM.
MOMENTS = ["init#1", "init#2", "propose#3", "observe#2"]


def stopped_as_it_should(code, stderr, sig, moment):
    """A stop, never an internal error: KeyboardInterrupt (exit -2 or 130) with the run's
    words; SIGTERM before the run began (Python's default handler) ends the process."""
    if sig == signal.SIGTERM and moment == "init#1":
        return code == -signal.SIGTERM
    return (code in (-signal.SIGINT, 130) and "KeyboardInterrupt: the run was" in stderr
            and "taskff._taskff.Error" not in stderr)


def python_moments(work, source, env):
    settings = ("{'tasks.count': 30, 'heldout.count': 4, 'heldout.at': [0, 15], "
                "'output.checkpoint_every': 5}")
    script = MOMENT_SCRIPT.replace("SETTINGS", settings)
    scene = str(source / "scenes" / "illustrative.json")
    ref = work / "moment_ref"
    finish([sys.executable, "-c", script, scene, "none", str(work / "no_marker"), str(ref), "0"],
           env, "the Python run (uninterrupted)")
    reference = read_results(ref, RESULT_FILES)
    for moment in MOMENTS:
        for sig in (signal.SIGINT, signal.SIGTERM):
            out, marker = work / f"moment_{moment}_{sig.name}", work / f"marker_{moment}_{sig.name}"
            command = [sys.executable, "-c", script, scene, moment, str(marker), str(out)]
            proc = subprocess.Popen(command + ["0"], env=env, stdout=subprocess.DEVNULL,
                                    stderr=subprocess.PIPE, text=True)
            deadline = time.monotonic() + 120
            while not marker.exists() and proc.poll() is None and time.monotonic() < deadline:
                time.sleep(0.005)
            proc.send_signal(sig)
            code, stderr = proc.wait(timeout=600), proc.stderr.read()
            if not marker.exists() or not stopped_as_it_should(code, stderr, sig, moment):
                raise SystemExit(f"soak: the Python run sent {sig.name} in {moment} exited "
                                 f"{code}:\n{stderr}")
            if (out / "checkpoint.json").exists():
                finish(command + ["1"], env, f"the Python run resumed after {sig.name} in {moment}")
            else:
                shutil.rmtree(out, ignore_errors=True)
                finish(command + ["0"], env, f"the Python run started again after {moment}")
            if read_results(out, RESULT_FILES) != reference:
                raise SystemExit(f"soak: the Python run stopped by {sig.name} in {moment} did "
                                 f"not resume to the uninterrupted files")
            print(f"moment {moment}: {sig.name} stopped the Python run (exit {code}), "
                  f"resumed: the same files", flush=True)


def program_moments(tool, source, work, env, rng):
    """identified_model through the program, a signal within task 2 (its plan, its
    identification or its run; plans of 6 iterations, so that the sanitizer build runs it in
    seconds): a stop at the phase's next step or after the task (128 + the signal, either
    way), resumed to the files of an uninterrupted run."""
    scene = str(source / "scenes" / "fig5_identified.json")
    args = [tool, "run", scene, "--no-plots", "--threads", "1",
            *run_settings("tasks.count=3", "heldout.count=2", "heldout.at=[]",
                          "heldout.refine=1", "output.checkpoint_every=1",
                          "learner.options.max_iterations=6")]
    reference = work / "identified_ref"
    finish(args + ["--out", str(reference)], env, "identified_model (uninterrupted)")
    expected = read_results(reference, RESULT_FILES)
    for sig in (signal.SIGINT, signal.SIGTERM):
        out = work / f"identified_{sig.name}"
        proc = subprocess.Popen(args + ["--out", str(out)], env=env, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE, text=True)
        curve = out / "curve.csv"
        while proc.poll() is None and (not curve.exists() or
                                       curve.read_text().count("\n") < 2):
            time.sleep(0.005)
        time.sleep(rng.uniform(0.05, 0.5))
        proc.send_signal(sig)
        code, stderr = proc.wait(timeout=600), proc.stderr.read()
        if code != 128 + sig or "Traceback" in stderr or "internal" in stderr:
            raise SystemExit(f"soak: identified_model sent {sig.name} amid a task exited "
                             f"{code} (not {128 + sig}):\n{stderr}")
        finish([tool, "run", "--resume", str(out), "--no-plots"], env,
               f"identified_model resumed after {sig.name}")
        if read_results(out, RESULT_FILES) != expected:
            raise SystemExit(f"soak: identified_model stopped by {sig.name} did not resume to "
                             f"the uninterrupted files")
        said = stderr.strip().splitlines()[-1] if stderr.strip() else ""
        print(f"moment identification/plan: {sig.name} stopped identified_model (exit {code}: "
              f"{said[:90]}), resumed: the same files", flush=True)


MEMORY_SCRIPT = """
import ctypes, resource, sys, taskff
libc = ctypes.CDLL("libc.so.6")
scene = taskff.load_scene(sys.argv[1], set={"tasks.count": 60, "heldout.count": 20,
                                            "heldout.at": [0, 30]})
resident, peaks = [], []
for i in range(int(sys.argv[3])):
    taskff.run(scene, out=f"{sys.argv[2]}/rep{i}", plots=False, progress=False)
    libc.malloc_trim(0)  # freed memory back to the system: what stays is held
    with open("/proc/self/statm") as f:
        resident.append(int(f.read().split()[1]) * 4)
    peaks.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)
print(" ".join(map(str, resident)))
print(" ".join(map(str, peaks)))
"""


def memory_does_not_grow(work, source, env, repetitions=12):
    r = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT, str(source / "scenes" / "fig5.json"),
                        str(work / "memory"), str(repetitions)], env=env, capture_output=True,
                       text=True, timeout=600)
    if r.returncode != 0:
        raise SystemExit(f"soak: the repeated in-process runs failed:\n{r.stderr}")
    resident, peaks = ([int(x) for x in line.split()] for line in r.stdout.splitlines()[-2:])
    print(f"resident memory (KiB) after each of {repetitions} in-process runs: {resident}; "
          f"the peak (getrusage): {peaks}")
    # What a run leaves held must not grow: the first runs warm up (imports, caches), so from
    # the 4th on the resident memory, freed memory returned (malloc_trim), stays within
    # 2 MiB. The peak is reported, not judged: it depends on how the held-out threads'
    # allocations overlapped (each thread may take a malloc arena), not on what is held.
    growth = resident[-1] - resident[3]
    if growth > 2048:
        raise SystemExit(f"soak: resident memory grew by {growth} KiB from the 4th run to the "
                         f"last ({resident})")


def main():
    a = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    a.add_argument("--tool", required=True)
    a.add_argument("--source", required=True, type=pathlib.Path)
    a.add_argument("--python", type=pathlib.Path, help="the built module's folder (build/python)")
    a.add_argument("--seconds", type=float, default=40)
    a.add_argument("--seed", type=int, default=int(os.environ.get("TASKFF_SOAK_SEED", "1")))
    args = a.parse_args()
    python_path = args.python
    env = env_with(python_path)
    if python_path is not None and subprocess.run([sys.executable, "-c", "import taskff"],
                                                  env=env, capture_output=True).returncode != 0:
        print("soak: the Python module does not import here: its runs are left out")
        python_path = None
    rng = random.Random(args.seed)
    print(f"soak: seed {args.seed} (--seed replays it), {args.seconds:.0f} s", flush=True)
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="taskff_soak_") as tmp:
        work = pathlib.Path(tmp)
        job_list = jobs(args.tool, args.source, python_path)
        references = {}
        for job in job_list:  # uninterrupted, one after another
            out = str(work / f"{job.name}_ref")
            finish(job.start(out), env, f"{job.name} (uninterrupted)")
            references[job.name] = read_results(out, job.files)
        program_moments(args.tool, args.source, work, env, rng)
        if python_path is not None:
            python_moments(work, args.source, env)
        rounds = 0
        while rounds < 1 or time.monotonic() - start < args.seconds:
            soak_round(rounds, work, job_list, references, rng, env)
            rounds += 1
        if python_path is not None:
            memory_does_not_grow(work, args.source, env)
    print(f"soak: {rounds} rounds of {len(job_list)} jobs, every one resumed to the "
          f"uninterrupted files, in {time.monotonic() - start:.0f} s")


if __name__ == "__main__":
    main()
