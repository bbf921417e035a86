"""tools/mutate --generate: draw mutants, run each against the suites that cover its file,
and report (see tools/mutate's --help and README "Mutation testing")."""
import fnmatch
import pathlib
import re
import subprocess
import time
from dataclasses import dataclass, field

from . import draw as drawing

FATES = ("killed", "survived", "not compiled", "timeout", "equivalent", "not run")
GENERATE_KEYS = {"exclude", "ci_files", "build", "test"}


@dataclass
class Result:
    mutant: object
    fate: str
    by: str = ""
    seconds: float = 0.0
    build_s: float = 0.0
    diff: str = ""
    entry: dict = field(default_factory=dict)


class Plan:
    """What a generated run mutates: the files, the candidates, the drawn mutants and
    the suite that covers each file."""

    def __init__(self, args, config, root):
        self.root = root
        gen = config.get("generate", {})
        unknown = sorted(set(gen) - GENERATE_KEYS)
        if unknown:
            raise SystemExit(f"mutate: [generate] has no key {', '.join(unknown)} (it takes "
                             f"{', '.join(sorted(GENERATE_KEYS))}): is a table header missing above it?")
        entries = []
        if args.rerun:
            entries = drawing.survivors_of(pathlib.Path(args.rerun).read_text())
            self.files = sorted({e["file"] for e in entries if (root / e["file"]).is_file()})
            self.source_of_files = f"the {len(entries)} survivors of {args.rerun}"
        else:
            self.files, self.source_of_files = self.select_files(args, gen)
        self.texts = {f: (root / f).read_text() for f in self.files}
        self.candidates, self.problems = drawing.candidates(root, self.files)
        if args.rerun:
            self.drawn, gone = drawing.rerun(self.candidates, entries, self.texts)
            self.problems += [f"survivor no longer in the code: {e['file']}: {e['operator']} on `{e['line_text']}` "
                              f"-> `{e['replacement']}`" for e in gone]
        else:
            self.drawn = drawing.draw(self.candidates, args.count, args.seed)
        self.resumed_from = args.resume
        self.carried = carried_results(args.resume, root, self.drawn, self.texts) if args.resume else {}
        equivalents = drawing.Equivalents(config.get("equivalent", []))
        self.stale = equivalents.stale(set(self.files), self.candidates, self.texts)
        self.marked = {m.key(): equivalents.match(m, self.texts[m.file]) for m in self.drawn}
        self.suites = config.get("suite", [])
        for n, s in enumerate(self.suites, 1):
            if not isinstance(s.get("files"), str) or not isinstance(s.get("tests"), str):
                raise SystemExit(f"mutate: [[suite]] number {n} needs files = \"GLOB\" and tests = \"REGEX\"")

    def select_files(self, args, gen):
        if args.files:
            return drawing.expand_files(self.root, args.files, gen.get("exclude", [])), "--files"
        if args.since:
            base, how = drawing.since_base(self.root, args.since), f"the merge-base of HEAD and {args.since}"
        else:
            base, how = drawing.default_base(self.root)
        files = drawing.changed_sources(self.root, base, gen.get("exclude", [])) if base else []
        if files:
            return files, f"C++ sources changed since {base[:12]} ({how})"
        if args.ci and gen.get("ci_files"):
            return drawing.expand_files(self.root, gen["ci_files"]), \
                f"[generate] ci_files (no C++ source changed since {base[:12] if base else 'the start'})"
        return [], f"no C++ source changed since {base[:12] if base else 'the start'} ({how})"

    def suite_for(self, name, module_dirs, module_tests):
        """The ctest regex (or the command project's suite) that covers file `name`:
        the first [[suite]] whose `files` glob matches, else its module's default."""
        for s in self.suites:
            if fnmatch.fnmatch(name, s["files"]):
                return s["tests"]
        for prefix, module in module_dirs:
            if name.startswith(prefix) and module in module_tests:
                return module_tests[module]
        return None


# What more tests cannot change: a survivor and a mutant not run are run again.
RESUMABLE = ("killed", "not compiled", "timeout")


def carried_results(report_path, root, drawn, texts):
    """--resume: the fates an earlier report of this same draw already has, by mutant
    number: {n: (fate, by, seconds, build_s)}. A row is carried only when it names the
    same mutant (place, operator, change), its file is as it was at the report's commit,
    and its fate is one that tests added since cannot change (killed, not compiled,
    timeout); survivors and "not run" rows run again, and equivalents are taken from
    mutants.toml again."""
    text = pathlib.Path(report_path).read_text()
    head = re.search(r"^`tools/mutate .*` at (\S+?)( with uncommitted changes)?\.$", text, re.M)
    if not head or head.group(2) or not re.fullmatch(r"[0-9a-f]{7,40}", head.group(1)):
        raise SystemExit(f"mutate: --resume {report_path}: its run names no clean commit, so what its mutants "
                         "ran against is unknown")
    commit = head.group(1)
    same = {f: subprocess.run(["git", "diff", "--quiet", commit, "--", f], cwd=root).returncode == 0
            for f in texts}
    rows = {}
    for row in re.finditer(r"^\| (\d+) \| (\S+) \| (\S+) \| (.*) \| (" + "|".join(FATES) +
                           r") \| (.*) \| (\d+) \((\d+)\) \|$", text, re.M):
        rows[int(row.group(1))] = row.groups()[1:]
    carried = {}
    for n, m in enumerate(drawn, 1):
        row = rows.get(n)
        if row and row[:3] == (drawing.where(m), m.operator, _cell(drawing.describe(m))) and \
                row[3] in RESUMABLE and same[m.file]:
            carried[n] = (row[3], row[4].replace("\\|", "|"), float(row[5]), float(row[6]))
    return carried


def stale_warnings(plan, config_name):
    return [f"stale [[equivalent]] in {config_name}: no mutant of {e['file']} matches it any more "
            f"({e['operator']} on `{e['line_text']}`)" for e in plan.stale]


def list_drawn(plan, seed, log):
    for n, m in enumerate(plan.drawn, 1):
        mark = "  [equivalent]" if plan.marked[m.key()] else \
            (f"  [{plan.carried[n][0]}, from the report]" if n in plan.carried else "")
        log(f"{n:4d}  {drawing.where(m)}  {m.operator:<10s} {drawing.describe(m)}{mark}")
    log(f"{len(plan.drawn)} mutants drawn of {len(plan.candidates)} candidates "
        f"in {len(plan.files)} file(s), seed {seed}")


def run_one(plan, scratch, m, suite, limit, left):
    """Applies m to the scratch copy, builds, tests, restores; returns (fate, by, seconds
    spent building). `left`: seconds of the budget left (None: no budget)."""
    path = scratch.path(m.file)
    original = path.read_text()
    if original != plan.texts[m.file]:
        raise SystemExit(f"mutate: {path} differs from {m.file}; the scratch copy is stale")
    path.write_text(m.apply(original))
    try:
        t0 = time.monotonic()
        built, out = scratch.build_for(suite, left)
        build_s = time.monotonic() - t0
        if built is None:
            return "not run", "the budget ran out while it built", build_s
        if not built:
            return "not compiled", _first_error(out), build_s
        cut = left is not None and left - build_s < limit
        status, failed, _ = scratch.test(suite, max(1.0, left - build_s) if cut else limit)
    finally:
        path.write_text(original)
    if status == "passed":
        return "survived", "", build_s
    if status == "timeout" and cut and not failed:
        return "not run", "the budget ran out while its tests ran", build_s
    if status == "timeout":
        return "timeout", ", ".join(failed[:2]) or f"over {limit:.0f} s", build_s
    return "killed", ", ".join(failed[:2]) or "a failing test", build_s


def _first_error(out):
    for line in out.splitlines():
        if "error:" in line:
            return line.split("error:", 1)[1].strip()[:100]
    return "does not build"


class Run:
    def __init__(self, plan, scratch, args, log, started):
        self.plan, self.scratch, self.args, self.log = plan, scratch, args, log
        self.results = []
        self.baseline_s = {}
        self.started = started  # the budget counts from here: copying and building too

    def baseline(self, suites):
        """Every suite must pass on the unmutated tree; their times set the default limit."""
        for suite in sorted(suites):
            self.log(f"mutate: baseline {suite or '(the test command)'}")
            t0 = time.monotonic()
            ok, out = self.scratch.build_for(suite)
            status, failed, out = self.scratch.test(suite, 3600) if ok else ("failed", ["the build"], out)
            self.baseline_s[suite] = time.monotonic() - t0
            if status != "passed":
                self.log(out[-3000:])
                self.log(f"mutate: the unmutated tree fails {failed or suite}; fix that first")
                return False
        return True

    def limit(self, suite):
        if self.args.mutant_timeout:
            return self.args.mutant_timeout
        return 3 * self.baseline_s.get(suite, 60) + 30

    def budget_left(self):
        """Seconds of --budget left, or None without one."""
        return None if not self.args.budget else self.args.budget - (time.monotonic() - self.started)

    def mutants(self, suites_of):
        total = len(self.plan.drawn)
        for n, m in enumerate(self.plan.drawn, 1):
            entry = self.plan.marked[m.key()]
            t0 = time.monotonic()
            build_s, left = 0.0, self.budget_left()
            carried = None if entry else self.plan.carried.get(n)
            if entry:
                fate, by = "equivalent", entry["why"]
            elif carried:
                fate, by, _, build_s = carried
            elif left is not None and left <= 0:
                fate, by = "not run", f"the {self.args.budget:.0f} s budget was spent"
            else:
                suite = suites_of[m.file]
                fate, by, build_s = run_one(self.plan, self.scratch, m, suite, self.limit(suite), left)
            r = Result(m, fate, by, carried[2] if carried else time.monotonic() - t0, build_s, entry=entry or {})
            if fate == "survived":
                r.diff = drawing.diff(m, self.plan.texts[m.file])
            self.results.append(r)
            self.log(f"[{n}/{total}] {fate.upper():12s} {drawing.where(m)} {m.operator} {drawing.describe(m)}"
                     + (f" <- {by}" if by and fate != "equivalent" else "")
                     + (f" (from {self.args.resume})" if carried else "")
                     + (f" [{r.seconds:.0f} s, {r.build_s:.0f} s of it building]" if build_s else ""))


def score(results):
    counts = {f: sum(r.fate == f for r in results) for f in FATES}
    valid = counts["killed"] + counts["survived"]
    return counts, (100.0 * counts["killed"] / valid if valid else None)


def _cell(text):
    return text.replace("|", "\\|")


def report(plan, run, command, commit, seconds, config_name):
    """The run as Markdown: what was drawn, a table of fates, the score, each survivor's diff."""
    counts, pct = score(run.results)
    total = len(run.results)
    lines = ["# Generated mutants", "",
             f"`{command}` at {commit}.", "",
             f"Files ({plan.source_of_files}): " + ", ".join(f"`{f}`" for f in plan.files) + ".",
             f"{len(plan.candidates)} candidate mutants; {total} drawn."
             + (f" {len(plan.carried)} of them are carried over from `{plan.resumed_from}` (its fates, their files "
                "unchanged since its commit); the rest ran here." if plan.resumed_from else ""), "",
             "| # | where | operator | change | fate | by | s (building) |", "|---|---|---|---|---|---|---|"]
    for n, r in enumerate(run.results, 1):
        m = r.mutant
        lines.append(f"| {n} | {drawing.where(m)} | {m.operator} | {_cell(drawing.describe(m))} | {r.fate} | "
                     f"{_cell(r.by)} | {r.seconds:.0f} ({r.build_s:.0f}) |")
    valid = counts["killed"] + counts["survived"]
    lines += ["", f"**Score: {counts['killed']} of {valid} killed"
              + (f" ({pct:.1f} %)" if pct is not None else "") + "** (killed / (killed + survived)).", ""]
    share = lambda k: f"{counts[k]} of {total} ({100.0 * counts[k] / total:.0f} %)" if total else "0"
    lines.append(f"Not compiled: {share('not compiled')}; timeout: {share('timeout')}; "
                 f"equivalent-marked: {share('equivalent')}"
                 + (f"; not run (budget): {share('not run')}" if counts["not run"] else "") + ".")
    base = ", ".join(f"{s or 'the test command'} {t:.0f} s" for s, t in sorted(run.baseline_s.items()))
    lines += ["", f"Time: {seconds:.0f} s in all" + (f" (baseline: {base})" if base else "") + "."]
    for p in plan.problems + stale_warnings(plan, config_name):
        lines += ["", f"Warning: {p}"]
    survivors = [(n, r) for n, r in enumerate(run.results, 1) if r.fate == "survived"]
    if survivors:
        lines += ["", "## Survivors", "",
                  "Each is a gap in the tests, or a mutant that cannot change behaviour: close the gap, "
                  f"or add the entry below to {config_name} with the argument in `why`."]
    for n, r in survivors:
        m = r.mutant
        lines += ["", f"### {n}. {drawing.where(m)}, {m.operator}", "", "```diff", r.diff.rstrip("\n"), "```", "",
                  "```toml", drawing.toml_entry(m, plan.texts[m.file]).rstrip("\n"), "```"]
    return "\n".join(lines) + "\n"
