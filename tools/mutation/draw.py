"""Which files a generated draw mutates, which mutants it draws, which of them are marked
equivalent, and how the result reads (tools/mutate --generate)."""
import difflib
import fnmatch
import pathlib
import random
import subprocess

from .cpp_tokens import TokenizeError
from .sites import ParseError, mutants_of

CPP_SUFFIXES = (".cpp", ".hpp", ".h", ".cc", ".cxx", ".hh", ".hxx")
# Never drawn from unless named by --files: the tests themselves, benchmarks, tools.
NOT_SOURCE = ("tests/", "bench/", "tools/")
# The base a default draw compares with, first that exists: a CI clone has only `main`.
BASE_REFS = ("origin/main", "main")


def git(root, *args):
    r = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True)
    return r.stdout.strip() if r.returncode == 0 else None


def default_base(root):
    """The commit a default draw's files changed since, and how it was chosen: the
    merge-base with origin/main or main; on main itself (nothing since the merge-base),
    the commit before HEAD, so CI on main mutates the last commit's files. None when
    there is no history to compare with (a shallow clone of one commit)."""
    head = git(root, "rev-parse", "HEAD")
    for ref in BASE_REFS:
        if git(root, "rev-parse", "--verify", "-q", ref + "^{commit}") is None:
            continue
        base = git(root, "merge-base", "HEAD", ref)
        if base and base != head:
            return base, f"the merge-base of HEAD and {ref}"
        break
    parent = git(root, "rev-parse", "--verify", "-q", "HEAD~1^{commit}")
    return (parent, "HEAD~1 (HEAD is the base branch itself)") if parent else (None, "no earlier commit")


def since_base(root, ref):
    """The commit `--since REF` means: the merge-base of HEAD and REF."""
    base = git(root, "merge-base", "HEAD", ref)
    if base is None:
        raise SystemExit(f"mutate: --since {ref}: not a commit this repository knows")
    return base


def changed_sources(root, base, exclude=()):
    """C++ sources changed since `base` (committed, staged, or only in the work tree) and
    new untracked ones; never tests, benchmarks or tools, nor what `exclude` globs match."""
    names = set((git(root, "diff", "--name-only", "--diff-filter=AMR", base) or "").split("\n"))
    names |= set((git(root, "ls-files", "-o", "--exclude-standard") or "").split("\n"))
    return sorted(n for n in names if n.endswith(CPP_SUFFIXES) and not n.startswith(NOT_SOURCE)
                  and (root / n).is_file() and not any(fnmatch.fnmatch(n, g) for g in exclude))


def expand_files(root, patterns, exclude=()):
    """The C++ files that --files names: paths or globs (`**` for any depth) relative to root.
    What a glob matches skips the `exclude` globs; a file named by its path is taken."""
    out = []
    for pattern in patterns:
        path = (root / pattern).resolve()
        named = path.is_file() and path.is_relative_to(root)
        found = [path.relative_to(root).as_posix()] if named else sorted(
            str(p.relative_to(root)) for p in root.glob(pattern) if p.is_file())
        found = [f for f in found if f.endswith(CPP_SUFFIXES)
                 and not any(d.startswith("build") for d in pathlib.PurePath(f).parts[:-1])
                 and (named or not any(fnmatch.fnmatch(f, g) for g in exclude))]
        if not found:
            raise SystemExit(f"mutate: --files {pattern}: no C++ file matches" + (" outside [generate] exclude" if exclude else ""))
        out += [f for f in found if f not in out]
    return sorted(out)


def candidates(root, files):
    """Every mutant of every file (sorted by file and position), and the files that
    could not be read as C++ (with why)."""
    out, problems = [], []
    for name in files:
        try:
            out += mutants_of(name, (root / name).read_text())
        except (ParseError, TokenizeError) as e:
            problems.append(f"{name}: not mutated, the parser cannot read it ({e})")
    return out, problems


def draw(all_mutants, count, seed):
    """`count` mutants drawn with random.Random(seed) from the candidates sorted by file
    and position, in the order drawn (so a --budget that stops the run early cuts a random
    part of the draw, not the last files); all of them, in sorted order, when count is 0
    or more than there are."""
    ordered = sorted(all_mutants, key=lambda m: m.key())
    if count <= 0 or count >= len(ordered):
        return ordered
    return random.Random(seed).sample(ordered, count)


def _collapse(text):
    return " ".join(text.split())


def lines_around(m, text):
    """The whole lines the mutant touches, before and after, with spaces collapsed."""
    first = text.rfind("\n", 0, m.start) + 1
    last = text.find("\n", m.end)
    last = len(text) if last < 0 else last
    return _collapse(text[first:last]), _collapse(text[first:m.start] + m.replacement + text[m.end:last])


def _given(entry, key):
    """An entry's key is given when it is not blank; `replacement` may be empty, as a line
    whose only statement is deleted becomes."""
    value = str(entry.get(key, ""))
    return key in entry if key == "replacement" else bool(value.strip())


class Equivalents:
    """The [[equivalent]] entries of tools/mutants.toml: a mutant argued to behave exactly
    like the original, matched by its file, operator and line text (not line number)."""

    KEYS = ("file", "line_text", "operator", "replacement", "why")

    def __init__(self, entries):
        for n, e in enumerate(entries, 1):
            missing = [k for k in self.KEYS if not _given(e, k)]
            if missing:
                raise SystemExit(f"mutate: [[equivalent]] number {n} has no {', '.join(missing)}")
        self.entries = entries
        self.used = set()

    def match(self, m, text):
        before, after = lines_around(m, text)
        for n, e in enumerate(self.entries):
            if (e["file"], e["operator"], _collapse(e["line_text"]), _collapse(e["replacement"])) == \
                    (m.file, m.operator, before, after):
                self.used.add(n)
                return e
        return None

    def stale(self, files, all_mutants, texts):
        """Entries for a file in this draw's files that no candidate of it matches any more."""
        for m in all_mutants:
            self.match(m, texts[m.file])
        return [e for n, e in enumerate(self.entries) if e["file"] in files and n not in self.used]


def survivors_of(report_text):
    """The survivors a report lists (its `[[equivalent]]` blocks, ready to paste), as
    entries with file, operator, line_text and replacement, in the report's order."""
    import re
    import tomllib
    entries = []
    for block in re.findall(r"^```toml\n(\[\[equivalent\]\]\n.*?)^```$", report_text, re.M | re.S):
        entry = tomllib.loads(block)["equivalent"][0]
        if all(_given(entry, k) for k in ("file", "operator", "line_text", "replacement")):
            entries.append(entry)
    return entries


def rerun(all_mutants, entries, texts):
    """The candidates that match `entries` (by file, operator and line text, as an
    [[equivalent]] does), in the entries' order, and the entries nothing matches any more."""
    drawn, gone = [], []
    for entry in entries:
        matcher = Equivalents([dict(entry, why=entry.get("why") or "-")])
        found = [m for m in all_mutants if m.file == entry["file"] and matcher.match(m, texts[m.file])]
        drawn += [m for m in found if m not in drawn]
        if not found:
            gone.append(entry)
    return drawn, gone


def toml_entry(m, text):
    before, after = lines_around(m, text)
    q = lambda s: '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return ("[[equivalent]]\n"
            f"file = {q(m.file)}\noperator = {q(m.operator)}\n"
            f"line_text = {q(before)}\nreplacement = {q(after)}\n"
            'why = "..."\n')


def diff(m, text):
    """A unified diff of the mutant against the file, three lines of context."""
    return "".join(difflib.unified_diff(text.splitlines(True), m.apply(text).splitlines(True),
                                        "a/" + m.file, "b/" + m.file, n=3))


def describe(m):
    """The change in one line: `original` -> `replacement`, or `original` deleted."""
    short = lambda s, n=48: (s if len(s) <= n else s[:n - 3] + "...")
    if not m.replacement:
        return f"`{short(_collapse(m.original))}` deleted"
    return f"`{short(_collapse(m.original))}` -> `{short(_collapse(m.replacement))}`"


def where(m):
    return f"{m.file}:{m.line}:{m.col}"
