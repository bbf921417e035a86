#!/usr/bin/env python3
"""tools/mutate --generate: the tokenizer, where mutants may go, the draw, and one run end
to end on a tiny project. Usage: mutate_test.py [TestClass ...] (ctest runs one class each)."""
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
MUTATE = ROOT / "tools" / "mutate"
sys.dont_write_bytecode = True
sys.path.insert(0, str(ROOT / "tools"))
from mutation.cpp_tokens import tokenize  # noqa: E402
from mutation.sites import mutants_of  # noqa: E402


def mutate(*args, timeout=60):
    r = subprocess.run([sys.executable, str(MUTATE), *args], cwd=ROOT, capture_output=True, text=True,
                       timeout=timeout)
    return r.returncode, r.stdout, r.stderr


def sites(code):
    """(operator, original, replacement) of every mutant of `code`."""
    return [(m.operator, m.original, m.replacement) for m in mutants_of("t.cpp", code)]


class TokenizerTest(unittest.TestCase):
    def texts(self, code, kind=None):
        return [t.text for t in tokenize(code) if kind is None or t.kind == kind]

    def test_comments_are_dropped(self):
        self.assertEqual(self.texts("a /* b < c */ + d // e > f\n- g"), ["a", "+", "d", "-", "g"])

    def test_a_string_or_character_is_one_token_whatever_it_holds(self):
        code = r'''f("a < b // \" c", '<', u8"x", R"x(raw ) " < )x", "s"s);'''
        self.assertEqual(self.texts(code, "string"), ['"a < b // \\" c"', 'u8"x"', 'R"x(raw ) " < )x"', '"s"s'])
        self.assertEqual(self.texts(code, "char"), ["'<'"])
        self.assertNotIn("<", self.texts(code, "punct"))

    def test_a_directive_with_its_continuations_is_one_token(self):
        toks = tokenize("#define A(x) \\\n  ((x) < 2)\nint a = A(1);\n")
        self.assertEqual(toks[0].kind, "pp")
        self.assertIn("< 2", toks[0].text)
        self.assertEqual([t.text for t in toks[1:]][:3], ["int", "a", "="])
        self.assertEqual(toks[1].line, 3)

    def test_compound_punctuators_are_single_tokens(self):
        self.assertEqual(self.texts("p->x << a >> b :: c <= d && e || f += g <=> h", "punct"),
                         ["->", "<<", ">>", "::", "<=", "&&", "||", "+=", "<=>"])

    def test_numbers_keep_separators_exponents_and_suffixes(self):
        self.assertEqual(self.texts("1'000'000 1e-3f 0x1Fu 2.5 .5 10ms", "number"),
                         ["1'000'000", "1e-3f", "0x1Fu", "2.5", ".5", "10ms"])


class SitesTest(unittest.TestCase):
    def test_template_brackets_are_not_relational_operators(self):
        code = ("void f() {\n  std::vector<int> a;\n  std::map<int, std::vector<float>> b;\n"
                "  if (static_cast<float>(n) < std::numeric_limits<float>::max()) g(a, b);\n}\n")
        relational = {o for op, o, _ in sites(code) if op == "relational"}
        self.assertEqual(relational, {"<"})
        self.assertEqual(len([s for s in sites(code) if s[0] == "relational"]), 5)

    def test_nothing_in_comments_strings_directives_asserts_or_log_text(self):
        code = ('#include <a>\n#define B (1 < 2)\nstatic_assert(sizeof(int) > 2, "x");\n'
                'void f(Logger& log) {\n  // a < b\n  /* c > d */\n  const char* s = "e < f";\n'
                '  log.info(format_text("%d", n + 1));\n  std::printf("%d", n * 2);\n}\n')
        self.assertEqual(sites(code), [])

    def test_code_under_a_conditional_is_not_mutated(self):
        code = "#ifdef X\nint f(int a) { return a + 1; }\n#endif\nint g(int a) { return a - 1; }\n"
        self.assertEqual({o for _, o, _ in sites(code)}, {"-", "1"})

    def test_declarations_are_not_deleted_and_their_declarators_not_mutated(self):
        code = "void f() {\n  float buf[64];\n  const int* p = &x;\n  int n = 3;\n  n = 4;\n}\n"
        self.assertEqual(sorted(sites(code)), sorted([
            ("constant", "3", "4"), ("constant", "3", "2"), ("constant", "3", "0"),
            ("constant", "4", "5"), ("constant", "4", "3"), ("constant", "4", "0"),
            ("statement", "n = 4;", "")]))

    def test_an_early_return_is_deleted_the_last_one_is_not(self):
        code = "int f(int a) {\n  if (a) return 1;\n  return 2;\n}\n"
        self.assertIn(("return", "return 1;", "{}"), sites(code))
        self.assertNotIn("return 2;", [o for _, o, _ in sites(code)])

    def test_neighbouring_arguments_swap_but_not_for_max_or_text(self):
        code = 'void f() {\n  g(a, b, c);\n  std::max(a, b);\n  h("x", a);\n}\n'
        swaps = [(o, r) for op, o, r in sites(code) if op == "swap"]
        self.assertEqual(swaps, [("a, b", "b, a"), ("b, c", "c, b")])

    def test_a_lambda_body_is_code(self):
        code = "auto f = [](int a) { g(a); return a * 2; };\n"
        self.assertIn(("statement", "g(a);", ""), sites(code))
        self.assertIn(("arithmetic", "*", "+"), sites(code))

    def test_text_joined_with_plus_is_not_arithmetic(self):
        code = 'std::string f(const std::string& name) {\n  std::string out;\n  out += name;\n' \
               '  return "a" + name + std::to_string(1);\n}\n'
        self.assertNotIn("arithmetic", [op for op, _, _ in sites(code)])


class DrawTest(unittest.TestCase):
    """After a change to the operators, regenerate the expected lists and review the diff:
      tools/mutate --generate --files tests/mutate/sites.cpp --list --count 0 > tests/mutate/sites.expected
      tools/mutate --generate --files tests/mutate/sites.cpp --list --count 12 --seed 7 \\
          > tests/mutate/sites_seed7.expected
    """
    FIXTURE = "tests/mutate/sites.cpp"

    def listing(self, *args):
        rc, out, err = mutate("--generate", "--files", self.FIXTURE, "--list", *args)
        self.assertEqual(rc, 0, err)
        return out

    def test_every_site_of_the_fixture_and_nothing_else(self):
        self.assertEqual(self.listing("--count", "0"), (HERE / "sites.expected").read_text())

    def test_a_seeded_draw_is_the_known_one(self):
        self.assertEqual(self.listing("--count", "12", "--seed", "7"), (HERE / "sites_seed7.expected").read_text())

    def test_the_same_seed_draws_the_same_mutants_and_another_seed_others(self):
        first = self.listing("--count", "12", "--seed", "3")
        self.assertEqual(first, self.listing("--count", "12", "--seed", "3"))
        self.assertNotEqual(first, self.listing("--count", "12", "--seed", "4"))
        self.assertEqual(len(re.findall(r"^ +\d+  ", first, re.M)), 12)

    def test_an_equivalent_entry_follows_its_line_not_its_number_and_goes_stale_with_it(self):
        project = HERE / "project"
        with tempfile.TemporaryDirectory() as tmp:
            copy = pathlib.Path(tmp)
            (copy / "mutants.toml").write_text((project / "mutants.toml").read_text())
            calc = (project / "calc.cpp").read_text()
            (copy / "calc.cpp").write_text("// one\n// two\n// three\n" + calc)
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "calc.cpp", "--count", "0", "--list")
            self.assertEqual(rc, 0, err)
            self.assertIn("calc.cpp:9:9  relational `<` -> `<=`  [equivalent]", out)
            self.assertNotIn("stale", out)
            (copy / "calc.cpp").write_text(calc.replace("if (v < lo) return lo;", "if (v < lo) return lo + 0;"))
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "calc.cpp", "--count", "0", "--list")
        self.assertEqual(rc, 0, err)
        self.assertNotIn("`<` -> `<=`  [equivalent]", out)
        self.assertIn("stale [[equivalent]] in mutants.toml: no mutant of calc.cpp matches it any more "
                      "(relational on `if (v < lo) return lo;`)", out)
        self.assertEqual(len(re.findall(r"  \[equivalent\]$", out, re.M)), 1)  # drain()'s still matches

    def test_a_deleted_statement_on_its_own_line_is_marked_by_its_entry_with_an_empty_replacement(self):
        # The report's ready-to-paste entry for such a survivor says replacement = "".
        project = HERE / "project"
        with tempfile.TemporaryDirectory() as tmp:
            copy = pathlib.Path(tmp)
            (copy / "mutants.toml").write_text((project / "mutants.toml").read_text() + (
                '\n[[equivalent]]\nfile = "calc.cpp"\noperator = "statement"\nline_text = "n = n;"\n'
                'replacement = ""\nwhy = "a no-op"\n'))
            calc = (project / "calc.cpp").read_text()
            (copy / "calc.cpp").write_text(calc.replace("  while (n > 0) --n;", "  n = n;\n  while (n > 0) --n;"))
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "calc.cpp", "--count", "0", "--list")
        self.assertEqual(rc, 0, err + out)
        self.assertRegex(out, r"(?m)^ +\d+  calc\.cpp:17:3  statement  `n = n;` deleted  \[equivalent\]$")
        self.assertNotIn("stale", out)

    def project_copy(self, tmp, generate_lines):
        copy = pathlib.Path(tmp)
        (copy / "src").mkdir()
        for name in ("calc.cpp", "calc.hpp"):
            (copy / "src" / name).write_text((HERE / "project" / name).read_text())
        (copy / "src" / "check.cpp").write_text((HERE / "project" / "check.cpp").read_text())
        (copy / "mutants.toml").write_text("[generate]\nbuild = \"true\"\ntest = \"true\"\n" + generate_lines)
        return copy

    def test_exclude_skips_what_a_glob_matches_but_not_a_file_named_by_its_path(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.project_copy(tmp, 'exclude = ["src/check.cpp", "src/*.hpp"]\n')
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "src/*.[ch]pp", "--list")
            self.assertEqual(rc, 0, err)
            self.assertIn("mutate: --files: src/calc.cpp\n", out)
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "src/*.cpp", "src/check.cpp", "--list")
            self.assertEqual(rc, 0, err)
            self.assertIn("mutate: --files: src/calc.cpp, src/check.cpp\n", out)
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "src/*.hpp", "--list")
            self.assertEqual(rc, 1)
            self.assertIn("--files src/*.hpp: no C++ file matches outside [generate] exclude", out + err)

    def test_a_key_generate_does_not_take_is_an_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            # A [[mutant]] header lost above its keys leaves them in [generate].
            self.project_copy(tmp, 'find = "a"\nreplace = "b"\n')
            rc, out, err = mutate("--generate", "--project", tmp, "--files", "src/calc.cpp", "--list")
        self.assertEqual(rc, 1)
        self.assertIn("[generate] has no key find, replace", out + err)

    def test_rerun_finds_a_reports_survivors_by_their_lines_wherever_they_moved(self):
        survivor = ('```toml\n[[equivalent]]\nfile = "calc.cpp"\noperator = "arithmetic"\n'
                    'line_text = "int twice(int v) { return v * 2; }"\n'
                    'replacement = "int twice(int v) { return v + 2; }"\nwhy = "..."\n```\n')
        gone = survivor.replace("v * 2", "v * 3").replace("v + 2", "v + 3")
        with tempfile.TemporaryDirectory() as tmp:
            copy = pathlib.Path(tmp)
            for name in ("calc.cpp", "calc.hpp", "check.cpp", "mutants.toml"):
                (copy / name).write_text((HERE / "project" / name).read_text())
            (copy / "calc.cpp").write_text("// one\n// two\n" + (HERE / "project" / "calc.cpp").read_text())
            report = copy / "report.md"
            report.write_text("# Generated mutants\n\n## Survivors\n\n### 1. calc.cpp:10:29, arithmetic\n\n"
                              + survivor + "\n### 2. calc.cpp:11:1, arithmetic\n\n" + gone)
            rc, out, err = mutate("--generate", "--project", tmp, "--rerun", str(report), "--list")
        self.assertEqual(rc, 0, err)
        self.assertIn("mutate: the 2 survivors of " + str(report) + ": calc.cpp\n", out)
        self.assertRegex(out, r"(?m)^   1  calc\.cpp:12:29  arithmetic `\*` -> `\+`$")
        self.assertEqual(len(re.findall(r"(?m)^ +\d+  ", out)), 1, out)
        self.assertIn("warning: survivor no longer in the code: calc.cpp: arithmetic on "
                      "`int twice(int v) { return v * 3; }`", out)

    def test_an_unknown_file_is_an_error(self):
        rc, out, err = mutate("--generate", "--files", "tests/mutate/no_such_file.cpp", "--list")
        self.assertEqual(rc, 1)
        self.assertIn("no C++ file matches", out + err)


class EndToEndTest(unittest.TestCase):
    """The fixture project (tests/mutate/project): calc.cpp, checked by check.cpp, built
    with g++ by the command its mutants.toml gives. Every one of its 26 mutants runs."""

    def project_copy(self, tmp):
        copy = pathlib.Path(tmp) / "project"
        copy.mkdir()
        for name in ("calc.cpp", "calc.hpp", "check.cpp", "mutants.toml"):
            (copy / name).write_text((HERE / "project" / name).read_text())
        return copy

    def test_in_place_mutates_the_project_itself_and_puts_every_file_back(self):
        # Seed 8's three: twice()'s survivor and two killed, in the project directory.
        with tempfile.TemporaryDirectory() as tmp:
            copy = self.project_copy(tmp)
            rc, out, err = mutate("--generate", "--project", str(copy), "--files", "calc.cpp", "--count", "3",
                                  "--seed", "8", "--mutant-timeout", "5", "--threshold", "0", "--in-place", timeout=300)
            self.assertEqual(rc, 0, out + err)
            self.assertIn("mutate: in place: " + str(copy), out)
            self.assertEqual((copy / "calc.cpp").read_text(), (HERE / "project" / "calc.cpp").read_text())
            self.assertFalse((copy / "build-mutate").exists(), "no scratch copy")
            self.assertRegex(out, r"(?m)^\[1/3\] SURVIVED +calc\.cpp:10:29 arithmetic")
            self.assertEqual(len(re.findall(r"^\[[23]/3\] KILLED ", out, re.M)), 2, out)
            self.assertIn("**Score: 2 of 3 killed (66.7 %)**", out)

    def test_no_baseline_runs_the_mutants_without_testing_the_unmutated_tree_first(self):
        # The project's suite fails unmutated: a baseline refuses, --no-baseline trusts the
        # caller (tools/test, right after its ctest) and every mutant is counted killed.
        with tempfile.TemporaryDirectory() as tmp:
            copy = self.project_copy(tmp)
            (copy / "check.cpp").write_text((copy / "check.cpp").read_text().replace(
                'twice(2) == 4, "twice(2) == 4"', 'twice(2) == 5, "twice(2) == 5"'))
            common = ("--generate", "--project", str(copy), "--files", "calc.cpp", "--count", "3", "--seed", "8",
                      "--mutant-timeout", "5", "--threshold", "0", "--in-place")
            rc, out, err = mutate(*common, timeout=300)
            self.assertEqual(rc, 2, out + err)
            self.assertIn("mutate: the unmutated tree fails", out)
            rc, out, err = mutate(*common, "--no-baseline", timeout=300)
        self.assertEqual(rc, 0, out + err)
        self.assertIn("mutate: no baseline (--no-baseline)", out)
        self.assertNotIn("mutate: baseline", out)
        self.assertEqual(len(re.findall(r"^\[[123]/3\] KILLED ", out, re.M)), 3, out)

    def test_a_signal_in_place_puts_the_mutated_file_back(self):
        # Seed 6 draws the mutant that never ends; SIGTERM while its test hangs.
        with tempfile.TemporaryDirectory() as tmp:
            copy = self.project_copy(tmp)
            original = (copy / "calc.cpp").read_text()
            p = subprocess.Popen([sys.executable, str(MUTATE), "--generate", "--project", str(copy), "--files",
                                  "calc.cpp", "--count", "1", "--seed", "6", "--mutant-timeout", "120", "--in-place"],
                                 cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
            try:
                for _ in range(600):  # up to a minute for the mutant to be in the file
                    if (copy / "calc.cpp").read_text() != original:
                        break
                    time.sleep(0.1)
                self.assertNotEqual((copy / "calc.cpp").read_text(), original, "the mutant was never applied")
                time.sleep(1.0)  # into its build or its test
                p.send_signal(signal.SIGTERM)
                out, _ = p.communicate(timeout=60)
            finally:
                p.kill()
            self.assertEqual(p.returncode, 130, out)
            self.assertIn("mutate: stopped; every mutated file is back as it was", out)
            self.assertEqual((copy / "calc.cpp").read_text(), original)

    def test_killed_survived_not_compiled_timeout_and_equivalent(self):
        with tempfile.TemporaryDirectory() as tmp:
            report = pathlib.Path(tmp) / "report.md"
            rc, out, err = mutate("--generate", "--project", "tests/mutate/project", "--files", "calc.cpp",
                                  "--count", "0", "--mutant-timeout", "5", "--scratch", tmp + "/scratch",
                                  "--report", str(report), timeout=600)
            self.assertEqual(rc, 0, out + err)
            text = report.read_text()
        rows = re.findall(r"^\| \d+ \| (calc\.cpp:\d+:\d+) \| (\w+) \| (.*?) \| ([a-z ]+) \|", text, re.M)
        fates = {(where, op, change): fate for where, op, change, fate in rows}
        self.assertEqual(len(fates), 26, text)
        expected = {
            # twice() is checked only at 2, where 2 * 2 == 2 + 2: a gap in check.cpp.
            ("calc.cpp:10:29", "arithmetic", "`*` -> `+`"): "survived",
            # lookup(int, const int*) does not exist.
            ("calc.cpp:14:45", "swap", "`table, 2` -> `2, table`"): "not compiled",
            # drain() never ends without --n.
            ("calc.cpp:17:17", "statement", "`--n;` -> `{}`"): "timeout",
            # Listed in project/mutants.toml with the reason.
            ("calc.cpp:6:9", "relational", "`<` -> `<=`"): "equivalent",
            ("calc.cpp:17:12", "relational", "`>` -> `!=`"): "equivalent",
        }
        for key, fate in fates.items():
            self.assertEqual(fate, expected.get(key, "killed"), key)
        self.assertIn("**Score: 21 of 22 killed (95.5 %)**", text)
        self.assertIn("-int twice(int v) { return v * 2; }\n+int twice(int v) { return v + 2; }", text)
        self.assertIn("add the entry below to tests/mutate/project/mutants.toml", text)
        self.assertIn('line_text = "int twice(int v) { return v * 2; }"', text)

    def test_resume_carries_an_earlier_runs_kills_and_runs_its_survivors_and_the_rest_again(self):
        head = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=ROOT, capture_output=True,
                              text=True).stdout.strip()
        # Seed 4's first three: twice()'s `*` -> `+` (a survivor: twice is checked only at 2),
        # `*` -> `/` and `<` -> `==` (both killed). The third row names another column, so it
        # is another mutant and runs anew.
        rows = ["| 1 | calc.cpp:10:29 | arithmetic | `*` -> `+` | survived |  | 3 (1) |",
                "| 2 | calc.cpp:10:29 | arithmetic | `*` -> `/` | killed | the earlier run's check | 7 (2) |",
                "| 3 | calc.cpp:6:10 | relational | `<` -> `==` | killed | the earlier run's check | 7 (2) |"]
        with tempfile.TemporaryDirectory() as tmp:
            earlier = pathlib.Path(tmp) / "earlier.md"
            earlier.write_text(f"# Generated mutants\n\n`tools/mutate --generate --count 3` at {head}.\n\n"
                               "| # | where | operator | change | fate | by | s (building) |\n"
                               "|---|---|---|---|---|---|---|\n" + "\n".join(rows) + "\n")
            rc, out, err = mutate("--generate", "--project", "tests/mutate/project", "--files", "calc.cpp",
                                  "--count", "3", "--seed", "4", "--resume", str(earlier), "--scratch",
                                  tmp + "/scratch", timeout=300)
            self.assertEqual(rc, 1, out + err)  # 2 of 3 killed is below the 80 % threshold
            self.assertRegex(out, r"(?m)^\[1/3\] SURVIVED +calc\.cpp:10:29 arithmetic `\*` -> `\+`( \[.*\])?$")
            self.assertRegex(out, r"(?m)^\[2/3\] KILLED +calc\.cpp:10:29 arithmetic `\*` -> `/` <- the earlier "
                                  r"run's check \(from " + re.escape(str(earlier)) + r"\)( \[.*\])?$")
            self.assertRegex(out, r"(?m)^\[3/3\] KILLED +calc\.cpp:6:9 relational `<` -> `==` <- (?!the earlier)")
            self.assertIn("3 drawn. 1 of them are carried over from `" + str(earlier) + "`", out)
            self.assertIn("| 2 | calc.cpp:10:29 | arithmetic | `*` -> `/` | killed | the earlier run's check | 7 (2) |",
                          out)
            # A run whose tree had uncommitted changes ran against code no commit holds.
            earlier.write_text(earlier.read_text().replace(f"at {head}.", f"at {head} with uncommitted changes."))
            rc, out, err = mutate("--generate", "--project", "tests/mutate/project", "--files", "calc.cpp",
                                  "--count", "3", "--seed", "4", "--resume", str(earlier), "--list")
        self.assertNotEqual(rc, 0)
        self.assertIn("its run names no clean commit", out + err)

    def test_the_budget_stops_a_mutant_that_would_run_past_it(self):
        # Seed 6 draws the one mutant that never ends; its own limit (60 s) is far off.
        with tempfile.TemporaryDirectory() as tmp:
            rc, out, err = mutate("--generate", "--project", "tests/mutate/project", "--files", "calc.cpp",
                                  "--count", "1", "--seed", "6", "--mutant-timeout", "60", "--budget", "6",
                                  "--scratch", tmp + "/scratch", timeout=50)
        self.assertEqual(rc, 0, out + err)
        self.assertRegex(out, r"\| 1 \| calc\.cpp:17:17 \| statement \| `--n;` -> `\{\}` \| not run \| "
                              r"the (budget ran out while its tests ran|6 s budget was spent) \|")
        self.assertIn("not run (budget): 1 of 1", out)


if __name__ == "__main__":
    unittest.main()
