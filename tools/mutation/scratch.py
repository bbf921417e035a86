"""The scratch copy a mutant is applied to, and how it is built and tested.

CMakeScratch is the curtain tree's: a Release build of a copy under build-mutate/, rebuilt
incrementally (only the test programs a mutant's suites run, and what they depend on) and
tested with ctest. CommandScratch is a project's own pair of shell commands (the
end-to-end test's tiny fixture project builds with g++ and tests with a script).

In place (--in-place), either one uses the tree itself: the mutant is written into the
tree's own file and restored after it (also on SIGINT or SIGTERM: see restore_on_signals),
and CMake builds in the tree's existing build directory, so a CI job that has just built
Release pays no second full build.
"""
import json
import os
import shutil
import signal
import subprocess

# ctest's words for a test that did not pass; the first is the only one that means
# "ran out of time" (a test's TIMEOUT property).
CTEST_FAILURES = ("Timeout", "Failed", "SEGFAULT", "Subprocess aborted", "Child aborted", "Exception",
                  "Not Run", "ILLEGAL", "BUS error", "OTHER_FAULT")


def copy_tree(root, source):
    """The tree as git sees it (tracked and new files, not ignored ones), or every file
    when root is not in a git work tree. A file is written only when it differs."""
    r = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=root, capture_output=True)
    if r.returncode == 0:
        names = [n for n in r.stdout.decode().split("\0") if n]
    else:
        names = [str(p.relative_to(root)) for p in root.rglob("*")
                 if p.is_file() and not any(part.startswith("build") for part in p.relative_to(root).parts)]
    for name in names:
        src, dst = root / name, source / name
        if not src.is_file():
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        if not dst.exists() or dst.read_bytes() != src.read_bytes():
            # A fresh mtime (copyfile, not copy2): the copy must look newer than what the
            # scratch build last compiled, or ninja would keep the stale object.
            shutil.copyfile(src, dst)
            shutil.copymode(src, dst)


def run_bounded(cmd, cwd, limit):
    """Runs cmd in its own process group, stopped after `limit` seconds (None: no limit):
    SIGINT first, so ninja and ctest clean up, then SIGKILL for the whole group.
    Returns (exit status or None when stopped, combined output)."""
    p = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         start_new_session=True)
    try:
        out, _ = p.communicate(timeout=limit)
        return p.returncode, out
    except BaseException as e:
        if not isinstance(e, subprocess.TimeoutExpired):  # stopped: take the build or test down too
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait()
            raise
        os.killpg(p.pid, signal.SIGINT)
        try:
            p.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        out, _ = p.communicate()
        return None, out


def restore_on_signals():
    """SIGTERM and SIGHUP raise KeyboardInterrupt, as SIGINT does, so the `finally` that
    puts a mutated file back runs however the run is stopped (short of SIGKILL)."""
    def stop(signum, _frame):
        raise KeyboardInterrupt(f"signal {signum}")
    for s in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, stop)


class CMakeScratch:
    """`build_dir` given: in place, the tree itself and that configured build."""

    def __init__(self, root, scratch, excluded, build_dir=None):
        self.root, self.scratch = root, scratch
        self.in_place = build_dir is not None
        self.source = root if self.in_place else scratch / "src"
        self.build_dir = build_dir if self.in_place else self.source / "build"
        self.excluded = excluded
        self._targets = {}

    def run(self, cmd):
        return subprocess.run(cmd, cwd=self.scratch, capture_output=True, text=True)

    def prepare(self, log):
        """Copies the tree, configures if needed and builds everything; None or an error."""
        if self.in_place:
            if not (self.build_dir / "build.ninja").exists():
                return f"mutate: --in-place: {self.build_dir} is not a configured build (no build.ninja)"
            self.scratch = self.build_dir
            log(f"mutate: in place: the tree's own files, built in {self.build_dir}")
            ok, out = self.build()
            return None if ok else out
        self.scratch.mkdir(parents=True, exist_ok=True)
        log(f"mutate: copying the tree to {self.source}")
        copy_tree(self.root, self.source)
        if not (self.build_dir / "build.ninja").exists():
            log("mutate: configuring the scratch build (Release, no benchmarks)")
            r = self.run(configure_command(self.source, self.build_dir))
            if r.returncode != 0:
                return r.stdout + r.stderr
        log("mutate: building the unmutated tree")
        ok, out = self.build()
        return None if ok else out

    def build(self, targets=None, limit=None):
        """(built, output); built is None when `limit` seconds ran out first."""
        status, out = run_bounded(["cmake", "--build", str(self.build_dir), "-j2"]
                                  + (["--target", *targets] if targets else []), self.scratch, limit)
        return (None if status is None else status == 0), out[-6000:]

    def targets(self, regex):
        """The build targets whose programs the suites matching `regex` run, or None
        (build everything) when a test's program is not a target this build knows."""
        if regex not in self._targets:
            r = self.run(["ctest", "--test-dir", str(self.build_dir), "-R", regex, "-E", self.excluded,
                          "--show-only=json-v1"])
            known = self.run(["ninja", "-C", str(self.build_dir), "-t", "targets", "all"]).stdout
            phony = {line.split(":")[0] for line in known.splitlines() if line.endswith(": phony")}
            wanted = set()
            for test in json.loads(r.stdout or "{}").get("tests", []):
                names = {os.path.basename(a) for a in test.get("command", [])} & phony
                if not names:
                    wanted = None
                    break
                wanted |= names
            self._targets[regex] = sorted(wanted) if wanted else None
        return self._targets[regex]

    def build_for(self, regex, limit=None):
        return self.build(self.targets(regex), limit)

    def test(self, regex, limit):
        """("passed" | "failed" | "timeout", the tests that failed first, output)."""
        status, out = run_bounded(["ctest", "--test-dir", str(self.build_dir), "-R", regex, "-E", self.excluded,
                                   "-j2", "--stop-on-failure", "--timeout", "300", "--no-tests=error"],
                                  self.scratch, limit)
        if status is None:
            return "timeout", [], out
        failed = []
        for line in out.splitlines():
            for word in CTEST_FAILURES:
                if f"({word}" in line and " - " in line:
                    failed.append((line.split(" - ", 1)[1].split(" (")[0].strip(), word))
        if status == 0:
            return "passed", [], out
        if failed and all(word == "Timeout" for _, word in failed):
            return "timeout", [n for n, _ in failed], out
        return "failed", [n for n, w in failed if w != "Timeout"] or [n for n, _ in failed], out

    def path(self, name):
        return self.source / name

    def finish(self, rebuild=True):
        """Leaves the build as the unmutated tree's (in place, later steps use it), unless
        `rebuild` is off: then the next build recompiles the files put back."""
        if self.in_place and rebuild:
            self.build()


def configure_command(source, build_dir):
    cmd = ["cmake", "-S", str(source), "-B", str(build_dir), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
           "-DCURTAIN_BUILD_BENCH=OFF"]
    if shutil.which("ccache") and "CMAKE_CXX_COMPILER_LAUNCHER" not in os.environ:
        cmd.append("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache")
    return cmd


class CommandScratch:
    """A project that builds with one shell command and tests with another, run in a copy
    of its directory; `{tests}` in the test command is replaced by the file's suite."""

    def __init__(self, root, scratch, build, test, in_place=False):
        self.root, self.scratch = root, scratch
        self.in_place = in_place
        self.source = root if in_place else scratch / "src"
        self.build_cmd, self.test_cmd = build, test

    def prepare(self, log):
        if self.in_place:
            log(f"mutate: in place: {self.root}")
        else:
            self.scratch.mkdir(parents=True, exist_ok=True)
            log(f"mutate: copying {self.root} to {self.source}")
            copy_tree(self.root, self.source)
        ok, out = self.build_for("")
        return None if ok else out

    def finish(self, rebuild=True):
        if self.in_place and rebuild:
            self.build_for("")

    def build_for(self, _suite, limit=None):
        status, out = run_bounded(["sh", "-c", self.build_cmd], self.source, limit)
        return (None if status is None else status == 0), out[-6000:]

    def test(self, suite, limit):
        status, out = run_bounded(["sh", "-c", self.test_cmd.replace("{tests}", suite)], self.source, limit)
        if status is None:
            return "timeout", [], out
        return ("passed" if status == 0 else "failed"), ([] if status == 0 else [suite or "the test command"]), out

    def path(self, name):
        return self.source / name


