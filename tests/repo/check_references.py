#!/usr/bin/env python3
"""The repository explains itself: every reference in it resolves inside it.

Checks every file git tracks and prints each offence as FILE:LINE: message:

  1. No file but CHANGELOG.md cites a tracker's issue number: the word issue (or issues)
     followed by a number, optionally after '#' or across a comment's line break.
  2. No file refers to a `shared` folder beside the repository (dot-dot, slash, shared, slash).
  3. Every relative link in a Markdown file ([text](target), ![alt](target),
     <img src="target">) names a tracked file or folder, and its #anchor, when it has one,
     a heading of the Markdown file it points to.
  4. Every repository path in README.md and docs/*.md (a word that starts with one of the
     top-level folders below and ends in a file extension, in backticks or not) and every
     docs/*.md or README.md a file anywhere names is tracked.

Usage: check_references.py [REPOSITORY]   (default: the repository holding this script)
Exit 0 when clean, 1 with the offences listed, 2 when git cannot list the files.
"""
import pathlib
import re
import subprocess
import sys

TOP_FOLDERS = ("server", "input", "render", "config", "tests", "tools", "bench", "docs", "cmake")
HISTORY_FILE = "CHANGELOG.md"

# Built from parts, so this file does not cite what it looks for.
ISSUE_NUMBER = re.compile(r"\bissue" + r"s?" + r"(?:[ \t]|\n[ \t]*(?://+|#+|\*|;+)?)*#?[0-9]+", re.IGNORECASE)
SHARED_FOLDER = "../" + "shared/"

FENCE = re.compile(r"^\s*(```|~~~)")
INLINE_CODE = re.compile(r"(`+)(.+?)\1")
MD_LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
IMG_SRC = re.compile(r"<img\b[^>]*\bsrc=\"([^\"]+)\"", re.IGNORECASE)
REPO_PATH = re.compile(r"(?<![\w./-])((?:" + "|".join(TOP_FOLDERS) + r")/[\w./-]*\.[A-Za-z0-9]+)(?![\w/-])")
DOC_NAME = re.compile(r"(?<![\w./-])((?:docs/[\w.-]+|README)\.md)(?![\w/-])")


def tracked_files(root):
    out = subprocess.run(["git", "-C", str(root), "ls-files", "-z"], capture_output=True, check=True)
    return [p for p in out.stdout.decode("utf-8", "surrogateescape").split("\0") if p]


def read_text(path):
    if not path.is_file():
        return None
    data = path.read_bytes()
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", "replace")


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def markdown_lines(text):
    """(line number, line) outside fenced code blocks."""
    fenced = False
    for number, line in enumerate(text.split("\n"), 1):
        if FENCE.match(line):
            fenced = not fenced
            continue
        if not fenced:
            yield number, line


def github_anchor(heading):
    text = INLINE_CODE.sub(lambda m: m.group(2), heading.strip()).lower()
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def anchors_of(text):
    seen = {}
    anchors = set()
    for _, line in markdown_lines(text):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        slug = github_anchor(m.group(1))
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        anchors.add(slug if n == 0 else f"{slug}-{n}")
    return anchors


class Checker:
    def __init__(self, root, files):
        self.root = root
        self.files = set(files)
        self.folders = {str(p) for f in files for p in pathlib.PurePosixPath(f).parents if str(p) != "."}
        self.texts = {}
        self.problems = []
        self.named = set()  # (file, line, path) already reported, so a path is reported once

    def text(self, name):
        if name not in self.texts:
            self.texts[name] = read_text(self.root / name)
        return self.texts[name]

    def report(self, name, line, message):
        self.problems.append(f"{name}:{line}: {message}")

    def tracked(self, path):
        return path in self.files or path in self.folders

    def check_words(self, name, text):
        if name != HISTORY_FILE:
            for m in ISSUE_NUMBER.finditer(text):
                self.report(name, line_of(text, m.start()), f"cites an issue number ({' '.join(m.group(0).split())!r}); history goes to {HISTORY_FILE}")
        for m in re.finditer(re.escape(SHARED_FOLDER), text):
            self.report(name, line_of(text, m.start()), f"refers to {SHARED_FOLDER}, outside the repository")

    def check_links(self, name, text):
        here = pathlib.PurePosixPath(name).parent
        for number, line in markdown_lines(text):
            prose = INLINE_CODE.sub("", line)
            targets = [m.group(1) for m in MD_LINK.finditer(prose)] + [m.group(1) for m in IMG_SRC.finditer(prose)]
            for target in targets:
                if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE):
                    continue  # http:, https:, mailto:
                path, _, anchor = target.partition("#")
                resolved = name if not path else normalise(here / path)
                if resolved is None or not self.tracked(resolved):
                    where = f"{resolved} is not a tracked file" if resolved else "it leaves the repository"
                    self.report(name, number, f"link to {target!r}: {where}")
                    self.named.add((name, number, resolved))
                    continue
                if anchor and resolved.endswith(".md") and resolved in self.files:
                    if anchor not in anchors_of(self.text(resolved)):
                        self.report(name, number, f"link to {target!r}: {resolved} has no heading #{anchor}")

    def check_paths(self, name, text, every_path):
        lines = text.split("\n")
        for number, line in enumerate(lines, 1):
            found = [m.group(1) for m in DOC_NAME.finditer(line)]
            if every_path:
                found += [m.group(1) for m in REPO_PATH.finditer(line)]
            for path in dict.fromkeys(found):
                if (name, number, path) in self.named:
                    continue
                if not self.tracked(path.rstrip("/")):
                    self.report(name, number, f"names {path}, which is not a tracked file")

    def run(self):
        for name in sorted(self.files):
            text = self.text(name)
            if text is None:
                continue
            self.check_words(name, text)
            if name == HISTORY_FILE:
                continue  # history names what was, by design
            is_doc = name == "README.md" or (name.startswith("docs/") and name.endswith(".md"))
            if name.endswith(".md"):
                self.check_links(name, text)
            self.check_paths(name, text, every_path=is_doc)
        return self.problems


def normalise(path):
    parts = []
    for part in path.parts:
        if part == "..":
            if not parts:
                return None
            parts.pop()
        elif part != ".":
            parts.append(part)
    return "/".join(parts)


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
    try:
        files = tracked_files(root)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_references: cannot list the tracked files of {root} with git: {e}", file=sys.stderr)
        return 2
    problems = Checker(root, files).run()
    for p in problems:
        print(p)
    print(f"check_references: {len(files)} tracked files, {len(problems)} problem(s)", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
