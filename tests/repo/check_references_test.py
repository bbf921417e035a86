#!/usr/bin/env python3
"""check_references.py on a small repository made here: it reports exactly the offences
planted in it, each at its file and line, and passes the same files once they are fixed.

Usage: check_references_test.py   (needs git and python3)
"""
import pathlib
import subprocess
import sys
import tempfile

CHECK = pathlib.Path(__file__).resolve().parent / "check_references.py"
# Spelled in parts, so this file does not trip the check it tests.
ISSUE = "iss" + "ue"
SHARED = ".." + "/shared/"
DOCS = "do" + "cs"

CLEAN = {
    "README.md": f"# x\n\nSee [the docs]({DOCS}/a.md#a-heading) and `server/sim/src/step.cpp`.\n",
    f"{DOCS}/a.md": "# A heading\n\n![pic](images/p.png) [back](../README.md) [here](#a-heading)\n"
                 "```\n[not a link](nowhere.md)\n```\n`tests/data/` and `config/*.toml` are not checked\n",
    f"{DOCS}/images/p.png": "\x89PNG\0binary",
    "server/sim/src/step.cpp": f"// {DOCS}/a.md, A heading\nint x;\n",
    "CHANGELOG.md": f"- fixed in {ISSUE} 12; removed `server/old.cpp` and {DOCS}/gone.md\n",
}

OFFENCES = {
    "server/sim/src/step.cpp": (f"// see {ISSUE} 12\n// and the {ISSUE}\n// 13 finding\n#include \"{SHARED}x.hpp\"\n"
                            f"// {DOCS}/missing.md says so\n"),
    f"{DOCS}/a.md": "# A heading\n\n[gone](gone.md) [bad anchor](../README.md#nope) ![p](images/q.png)\n"
                 "`input/nothing.hpp` and bench/absent.sh\n<img src=\"images/r.png\">\n",
}

EXPECTED = {
    f"server/sim/src/step.cpp:1: cites an {ISSUE} number ('{ISSUE} 12')",
    f"server/sim/src/step.cpp:2: cites an {ISSUE} number ('{ISSUE} // 13')",
    f"server/sim/src/step.cpp:4: refers to {SHARED}",
    f"server/sim/src/step.cpp:5: names {DOCS}/missing.md",
    f"{DOCS}/a.md:3: link to 'gone.md'",
    f"{DOCS}/a.md:3: link to '../README.md#nope': README.md has no heading #nope",
    f"{DOCS}/a.md:3: link to 'images/q.png'",
    f"{DOCS}/a.md:4: names input/nothing.hpp",
    f"{DOCS}/a.md:4: names bench/absent.sh",
    f"{DOCS}/a.md:5: link to 'images/r.png'",
}


def make_repo(root, files):
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(text.encode("latin-1") if "\0" in text else text.encode())
    subprocess.run(["git", "init", "-q", str(root)], check=True)
    subprocess.run(["git", "-C", str(root), "add", "-A"], check=True)


def run_check(root):
    r = subprocess.run([sys.executable, str(CHECK), str(root)], capture_output=True, text=True)
    return r.returncode, [line for line in r.stdout.splitlines() if line]


def main():
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        clean = pathlib.Path(tmp) / "clean"
        make_repo(clean, CLEAN)
        code, lines = run_check(clean)
        if code != 0 or lines:
            failures.append(f"the clean repository failed (exit {code}):\n  " + "\n  ".join(lines))

        broken = pathlib.Path(tmp) / "broken"
        make_repo(broken, {**CLEAN, **OFFENCES})
        code, lines = run_check(broken)
        if code != 1:
            failures.append(f"the broken repository exited {code}, not 1")
        for want in sorted(EXPECTED):
            if not any(line.startswith(want) for line in lines):
                failures.append(f"not reported: {want}")
        for line in lines:
            if not any(line.startswith(want) for want in EXPECTED):
                failures.append(f"reported but not planted: {line}")
    for f in failures:
        print(f)
    print(f"check_references_test: {len(failures)} failure(s)", file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
