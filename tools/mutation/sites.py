"""Where a mutant can go in a C++ file, and what it changes there.

mutants_of(path, text) tokenizes the file (mutation/cpp_tokens.py), finds its structure
(namespace and class scopes, function bodies, statements, conditions, initializers,
template argument lists) and returns every mutant of the standard operators:

  relational    < <= > >= == != : each replaced by each other one
  arithmetic    binary + - * / and += -= *= /= : each replaced by each other one
  logical       && <-> ||
  negate        a unary ! removed; an if/while/do condition negated; true <-> false
  constant      an integer or floating literal + 1, - 1 and 0
  statement     an expression statement (a call, an assignment, ++, break, continue) deleted
  return        a return statement deleted, except the last one of a function body
  swap          two neighbouring arguments of a call (or a braced initializer) swapped

Nothing is drawn from comments, string and character literals, preprocessor lines, code
under #if/#ifdef (its branch may not be the one compiled), template argument lists
(types), declarators (what a declaration names: array bounds, pointer and reference
marks), static_assert, decltype, sizeof, alignas, noexcept and attributes, case labels,
or the arguments of logging and formatting calls (their text is not behaviour); a
logging statement is not deleted either. A site whose mutant cannot compile is rarer for
it, not impossible: tools/mutate counts such mutants as "not compiled".
"""
import re
from dataclasses import dataclass

from .cpp_tokens import tokenize

KEYWORDS = set("""
alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t char16_t
char32_t class compl concept const consteval constexpr constinit const_cast continue co_await
co_return co_yield decltype default delete do double dynamic_cast else enum explicit export
extern false float for friend goto if inline int long mutable namespace new noexcept not not_eq
nullptr operator or or_eq private protected public register reinterpret_cast requires return
short signed sizeof static static_assert static_cast struct switch template this thread_local
throw true try typedef typeid typename union unsigned using virtual void volatile wchar_t while
xor xor_eq override final
""".split())
OPERAND_KEYWORDS = {"this", "true", "false", "nullptr"}
SPECIFIERS = {"const", "constexpr", "static", "thread_local", "volatile", "inline", "mutable",
              "extern", "register", "typename", "unsigned", "signed", "long", "short", "constinit"}
BUILTIN_TYPES = {"auto", "bool", "char", "char8_t", "char16_t", "char32_t", "double", "float",
                 "int", "void", "wchar_t"}
# Calls whose arguments are text for a person (a log line, a message, a format).
TEXT_CALLEES = {"info", "warn", "error", "debug", "printf", "fprintf", "snprintf", "vsnprintf",
                "format_text", "format", "format_to", "puts", "fputs", "perror",
                "runtime_error", "logic_error", "invalid_argument", "out_of_range"}
# Calls whose arguments say nothing in order (or in every order alike, for finite values).
COMMUTATIVE_CALLEES = {"max", "min", "fmax", "fmin", "hypot", "swap", "gcd", "lcm"}
# Parenthesised groups that hold no behaviour to mutate.
OPAQUE_CALLEES = {"static_assert", "decltype", "sizeof", "alignof", "alignas", "noexcept",
                  "typeid", "requires"}
STREAMS = {"cout", "cerr", "clog"}
# Calls (and a type) whose result is a std::string: + and += next to them join text.
TEXT_RESULTS = {"string", "to_string", "format_text", "str", "substr", "string_view"}

RELATIONAL = ["<", "<=", ">", ">=", "==", "!="]
ARITHMETIC = ["+", "-", "*", "/"]
COMPOUND = ["+=", "-=", "*=", "/="]
OPENERS = {"(": ")", "[": "]", "{": "}"}


@dataclass(frozen=True)
class Mutant:
    file: str         # path as given, relative to the project root
    start: int        # the replaced span of the file's text
    end: int
    replacement: str
    operator: str
    line: int         # 1-based line and column of the span's start
    col: int
    original: str     # the file's text in the span

    def key(self):
        return (self.file, self.start, self.end, self.operator, self.replacement)

    def apply(self, text):
        return text[:self.start] + self.replacement + text[self.end:]


class ParseError(ValueError):
    pass


def _conditional_regions(tokens):
    """Indices of the tokens inside #if/#ifdef/#ifndef blocks (include guards excepted)."""
    inside, guards, depth = set(), [], 0
    for k, t in enumerate(tokens):
        if t.kind != "pp":
            if depth > 0:
                inside.add(k)
            continue
        words = t.text[1:].split()
        directive = words[0] if words else ""
        if directive in ("if", "ifdef", "ifndef"):
            following = tokens[k + 1].text[1:].split()[:2] if k + 1 < len(tokens) and tokens[k + 1].kind == "pp" else []
            guard = directive == "ifndef" and len(words) > 1 and following == ["define", words[1]]
            guards.append(guard)
            depth += 0 if guard else 1
        elif directive == "endif" and guards:
            depth -= 0 if guards.pop() else 1
    return inside


class _File:
    """One file's tokens and the flags the structure pass sets on them."""

    def __init__(self, path, text):
        self.path, self.text = path, text
        raw = tokenize(text)
        hidden = _conditional_regions(raw)
        self.toks = [t for t in raw if t.kind != "pp"]
        self.hidden = [False] * len(self.toks)
        j = 0
        for k, t in enumerate(raw):
            if t.kind != "pp":
                self.hidden[j] = k in hidden
                j += 1
        n = len(self.toks)
        self.match = self._match_brackets()
        self.tmpl = [False] * n      # inside a template argument list, brackets included
        self.opaque = [False] * n    # attributes, static_assert, text calls, operator names...
        self.expr = [False] * n      # in an expression: operators and literals here mutate
        self.conditions = []         # (first, last) token indices of negatable conditions
        self.statements = []         # (first, last, braceless, kind) deletable statements
        self._mark_templates()
        self._mark_opaque()

    # ---- helpers -------------------------------------------------------------------------
    def t(self, k):
        return self.toks[k].text if 0 <= k < len(self.toks) else ""

    def is_ident(self, k):
        return 0 <= k < len(self.toks) and self.toks[k].kind == "ident" and self.toks[k].text not in KEYWORDS

    def _match_brackets(self):
        match, stack = {}, []
        for k, tok in enumerate(self.toks):
            if tok.kind != "punct":
                continue
            if tok.text in OPENERS:
                stack.append(k)
            elif tok.text in (")", "]", "}"):
                if not stack or OPENERS[self.toks[stack[-1]].text] != tok.text:
                    raise ParseError(f"line {tok.line}: unbalanced {tok.text!r}")
                o = stack.pop()
                match[o], match[k] = k, o
        if stack:
            raise ParseError(f"line {self.toks[stack[-1]].line}: unclosed {self.toks[stack[-1]].text!r}")
        return match

    def _template_close(self, k, defaults):
        """The index of the `>` closing a template argument list opened at k, or None.
        `defaults`: a template's parameter list, where `=` gives a default."""
        depth, j = 1, k + 1
        while j < len(self.toks) and j < k + 400:
            s = self.t(j)
            if s in OPENERS:
                j = self.match[j] + 1
                continue
            if s in (")", "]", "}", ";", "{", "&&", "||", "?") or s in ("return", "if", "while", "for"):
                return None
            if s == "=" and not defaults:
                return None
            if s == "<":
                if not (self.is_ident(j - 1) or self.t(j - 1) == "template"):
                    return None
                depth += 1
            elif s == ">":
                depth -= 1
            elif s == ">>":
                depth -= 2
                if depth < 0:
                    return None
            if depth == 0:
                return j
            j += 1
        return None

    def _mark_templates(self):
        k = 0
        while k < len(self.toks):
            opens = self.t(k) == "<" and (self.is_ident(k - 1) or self.t(k - 1) in ("template", "static_cast",
                                           "dynamic_cast", "const_cast", "reinterpret_cast"))
            close = self._template_close(k, defaults=self.t(k - 1) == "template") if opens else None
            if close is not None:
                for j in range(k, close + 1):
                    self.tmpl[j] = True
                k = close + 1
            else:
                k += 1

    def _mark_opaque(self):
        n = len(self.toks)
        for k in range(n):
            s = self.t(k)
            if s == "[" and self.t(k + 1) == "[" and k + 1 in self.match:  # [[attribute]]
                for j in range(k, self.match[k] + 1):
                    self.opaque[j] = True
            elif s == "(" and (self.t(k - 1) in OPAQUE_CALLEES or self.t(k - 1) in TEXT_CALLEES):
                for j in range(k - 1, self.match[k] + 1):
                    self.opaque[j] = True
            elif s == "operator":
                j = k + 1
                if self.t(j) in ("(", "["):
                    j = self.match[j] + 1
                while j < n and self.t(j) != "(":
                    j += 1
                for m in range(k, j):
                    self.opaque[m] = True

    def skip_group(self, k):
        """Index after the bracket group or template list starting at k (or after token k)."""
        if self.t(k) in OPENERS:
            return self.match[k] + 1
        if self.tmpl[k] and self.t(k) == "<":
            j = k
            while j < len(self.toks) and self.tmpl[j]:
                j += 1
            return j
        return k + 1

    def find(self, k, end, texts):
        """The first index in [k, end) at bracket depth 0 whose text is in `texts` (or end)."""
        while k < end:
            if self.t(k) in texts and not self.tmpl[k]:
                return k
            k = self.skip_group(k)
        return end


class _Parser(_File):
    """Walks scopes and statements, setting expr/decl flags and recording statements."""

    # ---- declaration scopes (namespace, class, file) -------------------------------------
    def decl_scope(self, k, end):
        while k < end:
            k = self.decl_item(k, end)

    def decl_item(self, k, end):
        s = self.t(k)
        if s == ";":
            return k + 1
        if s in ("public", "private", "protected") and self.t(k + 1) == ":":
            return k + 2
        if s == "template" and self.t(k + 1) == "<":
            return self.skip_group(k + 1)
        if s == "namespace":
            j = self.find(k, end, {"{", ";"})
            if self.t(j) == "{":
                self.decl_scope(j + 1, self.match[j])
                return self.match[j] + 1
            return j + 1
        if s == "extern" and self.toks[k + 1].kind == "string" and self.t(k + 2) == "{":
            self.decl_scope(k + 3, self.match[k + 2])
            return self.match[k + 2] + 1
        if s == "[" and self.t(k + 1) == "[":
            return self.match[k] + 1
        if s == "friend":
            return self.declaration(k + 1, end, local=False)
        if s in ("using", "typedef", "static_assert"):
            return self.find(k, end, {";"}) + 1
        if s in ("struct", "class", "union", "enum"):
            return self.type_definition(k, end)
        return self.declaration(k, end, local=False)

    def type_definition(self, k, end):
        j = self.find(k, end, {"{", ";", "=", "("})
        if self.t(j) != "{":  # a forward declaration, or a variable of an elaborated type
            return self.declaration(k, end, local=False) if self.t(j) in ("=", "(") else j + 1
        close = self.match[j]
        if self.t(k) == "enum":
            self.expression(j + 1, close)
        else:
            self.decl_scope(j + 1, close)
        semi = self.find(close + 1, end, {";"})
        self.declarators(close + 1, semi, local=False)
        return semi + 1

    def declaration(self, k, end, local):
        """A declaration at k: variables (with initializers) or a function (with a body)."""
        first = self.find_name_end(k, end)
        if self.t(first) == "(" and not local:
            return self.function(k, first, end)
        semi = self.find(k, end, {";"})
        self.declarators(k, semi, local)
        return semi + 1

    def find_name_end(self, k, end):
        """The first of ( = { ; , at depth 0 after k, stepping over operator names."""
        j = k
        while j < end:
            s = self.t(j)
            if s == "operator":
                j += 1
                if self.t(j) in ("(", "["):
                    j = self.match[j] + 1
                while j < end and self.t(j) != "(":
                    j += 1
                return j
            if s in ("(", "=", "{", ";", ",", ":") and not self.tmpl[j]:
                return j
            j = self.skip_group(j) if s == "[" or self.tmpl[j] else j + 1
        return end

    def function(self, k, paren, end):
        self.parameters(paren)
        j = self.match[paren] + 1
        while j < end and self.t(j) not in ("{", ";", "=", ":"):
            j = self.skip_group(j) if self.t(j) == "(" else j + 1
        if self.t(j) == "=":  # = default, = delete, = 0
            return self.find(j, end, {";"}) + 1
        if self.t(j) == ";":
            return j + 1
        if self.t(j) == ":":
            j = self.member_initializers(j + 1, end)
        if self.t(j) != "{":
            raise ParseError(f"line {self.toks[min(j, len(self.toks) - 1)].line}: no function body")
        return self.block(j, function_body=True)

    def parameters(self, paren):
        """Default arguments are expressions; the rest of a parameter list is declarators."""
        close = self.match[paren]
        j = paren + 1
        while j < close:
            comma = self.find(j, close, {","})
            eq = self.find(j, comma, {"="})
            if eq < comma:
                self.expression(eq + 1, comma)
            j = comma + 1

    def member_initializers(self, j, end):
        """`name(args), name{args}` after a constructor's `:`; returns the body's `{`."""
        while j < end:
            while j < end and self.t(j) not in ("(", "{"):
                j = self.skip_group(j)
            if self.t(j) == "{" and self.t(j - 1) in (")", "}"):
                return j
            if self.t(j) == "{" and not self.is_ident(j - 1) and not (self.tmpl[j - 1] and self.t(j - 1) != "<"):
                return j
            self.expression(j - 1, self.match[j] + 1)
            j = self.match[j] + 1
            if self.t(j) == ",":
                j += 1
            elif self.t(j) == "{":
                return j
        return end

    def declarators(self, k, semi, local):
        """Each `name = init`, `name(args)`, `name{init}` of a declaration: inits are expressions."""
        j = k
        while j < semi:
            stop = self.find_name_end(j, semi)
            s = self.t(stop)
            if s == "=":
                comma = self.find(stop + 1, semi, {","})
                self.expression(stop + 1, comma)
                stop = comma
            elif s in ("(", "{"):
                if s == "(" and not local:  # a function declaration among declarators
                    self.parameters(stop)
                    stop = self.find(stop, semi, {","})
                else:
                    self.expression(stop, self.match[stop] + 1)
                    stop = self.find(self.match[stop] + 1, semi, {","})
            elif s == ":":  # a bit-field width
                stop = self.find(stop, semi, {","})
            j = stop + 1

    # ---- code ------------------------------------------------------------------------------
    def block(self, open_, function_body=False):
        close = self.match[open_]
        k = open_ + 1
        top = []
        while k < close:
            begin = len(self.statements)
            k = self.statement(k, close, braceless=False)
            top.append(self.statements[begin:])
        if function_body and top and top[-1]:
            last = top[-1][-1]
            if last[3] == "return" and last[2] is False:
                self.statements.remove(last)
        return close + 1

    def statement(self, k, end, braceless):
        s = self.t(k)
        if s == "[" and self.t(k + 1) == "[":  # an attribute
            return self.statement(self.match[k] + 1, end, braceless)
        if s == "{":
            return self.block(k)
        if s == ";":
            return k + 1
        if s in ("if", "while", "switch"):
            j = k + 1
            if self.t(j) in ("constexpr", "!"):
                j += 1
            self.condition(j, negatable=s != "switch")
            j = self.statement(self.match[j] + 1, end, braceless=True)
            if s == "if" and self.t(j) == "else":
                j = self.statement(j + 1, end, braceless=True)
            return j
        if s == "for":
            self.for_header(k + 1)
            return self.statement(self.match[k + 1] + 1, end, braceless=True)
        if s == "do":
            j = self.statement(k + 1, end, braceless=True)
            if self.t(j) == "while":
                self.condition(j + 1, negatable=True)
                j = self.match[j + 1] + 1
            return j + 1 if self.t(j) == ";" else j
        if s == "case":
            return self.find_label_colon(k + 1, end) + 1
        if s == "default" and self.t(k + 1) == ":":
            return k + 2
        if s == "try":
            j = self.block(k + 1)
            while self.t(j) == "catch":
                j = self.block(self.match[j + 1] + 1)
            return j
        if self.is_ident(k) and self.t(k + 1) == ":":
            return k + 2  # a label
        semi = self.find(k, end, {";"})
        if s in ("return", "co_return"):
            self.expression(k + 1, semi)
            self.statements.append((k, semi, braceless, "return"))
        elif s in ("break", "continue"):
            self.statements.append((k, semi, braceless, "statement"))
        elif s in ("goto", "using", "typedef", "static_assert", "asm"):
            pass
        elif s in ("struct", "class", "union", "enum"):
            return self.type_definition(k, end)
        elif self.looks_like_declaration(k, semi):
            return self.declaration(k, end, local=True)
        else:
            self.expression(k, semi)
            if not self.is_text_statement(k, semi):
                self.statements.append((k, semi, braceless, "statement"))
        return semi + 1

    def find_label_colon(self, k, end):
        while k < end and self.t(k) != ":":
            k = self.skip_group(k)
        return k

    def condition(self, paren, negatable):
        close = self.match[paren]
        semi = self.find(paren + 1, close, {";"})
        start = paren + 1
        if semi < close:  # if (init; condition)
            if self.looks_like_declaration(start, semi):
                self.declarators(start, semi, local=True)
            else:
                self.expression(start, semi)
            start = semi + 1
        if self.looks_like_declaration(start, close):
            self.declarators(start, close, local=True)
            return
        self.expression(start, close)
        if negatable and start < close and self.t(start) != "!":
            self.conditions.append((start, close - 1))

    def for_header(self, paren):
        close = self.match[paren]
        first = self.find(paren + 1, close, {";"})
        if first == close:  # range-for: declaration : range
            colon = self.find(paren + 1, close, {":"})
            self.expression(colon + 1, close)
            return
        second = self.find(first + 1, close, {";"})
        if self.looks_like_declaration(paren + 1, first):
            self.declarators(paren + 1, first, local=True)
        else:
            self.expression(paren + 1, first)
        self.expression(first + 1, second)
        self.expression(second + 1, close)

    def looks_like_declaration(self, k, end):
        j, specified = k, False
        while self.t(j) in SPECIFIERS or self.t(j) in ("struct", "class", "enum"):
            j += 1
            specified = True
        if j >= end:
            return False
        if specified or self.t(j) in BUILTIN_TYPES:
            return True
        if self.t(j) == "::":
            j += 1
        if not self.is_ident(j):
            return False
        j += 1  # the type's name: a::b<c>::d
        while j < end and (self.tmpl[j] or (self.t(j) == "::" and self.is_ident(j + 1))):
            j = self.skip_group(j) if self.tmpl[j] else j + 2
        while j < end and self.t(j) in ("*", "&", "&&", "const", "volatile"):
            j += 1
        return self.is_ident(j) and self.t(j + 1) in ("=", ";", ",", "(", "{", "[", ":", "")

    def is_text_statement(self, k, semi):
        """A log call, a statement writing to std::cout, std::cerr or std::clog, or a
        `(void)x;` (which only says x is unused)."""
        if [self.t(k), self.t(k + 1), self.t(k + 2)] == ["(", "void", ")"]:
            return True
        j = k
        while j < semi and (self.is_ident(j) or self.t(j) in (".", "->", "::")):
            j += 1
        if self.t(j) == "(" and self.t(j - 1) in TEXT_CALLEES:
            return True
        return any(self.t(m) in STREAMS and self.t(m - 1) == "::" for m in range(k, semi))

    def expression(self, k, end):
        """Marks [k, end) as expression tokens; a lambda's body is parsed as code."""
        j = k
        while j < end:
            s = self.t(j)
            if s == "[" and not self.operand_end(j - 1) and self.t(j + 1) != "[":
                j = self.lambda_(j, end)
                continue
            self.expr[j] = True
            j += 1

    def lambda_(self, k, end):
        j = self.match[k] + 1
        if self.t(j) == "(":
            self.parameters(j)
            j = self.match[j] + 1
        while j < end and self.t(j) != "{":
            j = self.skip_group(j) if self.t(j) == "(" else j + 1
        if j >= end:
            return j
        return self.block(j, function_body=True)

    def kind_of(self, first, last):
        """What an argument is, as far as tokens tell: text, a lambda, or anything else."""
        if first == last and self.toks[first].kind == "string":
            return "text"
        if self.t(first) == "[" and self.match.get(first, last) < last:
            return "lambda"
        return "value"

    def string_names(self):
        """Names this file declares as std::string (variables, parameters, members)."""
        if not hasattr(self, "_string_names"):
            names = set()
            for k, tok in enumerate(self.toks):
                if tok.text == "string" and self.t(k - 1) == "::" and self.t(k - 2) == "std":
                    j = k + 1
                    while self.t(j) in ("&", "*", "const"):
                        j += 1
                    if self.is_ident(j):
                        names.add(self.t(j))
            self._string_names = names
        return self._string_names

    def joins_text(self, k):
        """Whether the + or += at k joins strings: a literal, a std::string name or a
        call returning text on either side (arithmetic mutants of it cannot compile)."""
        left, right = k - 1, k + 1
        if self.t(left) == ")":
            left = self.match[left] - 1
        while self.t(right + 1) in ("::", ".", "->") and self.is_ident(right + 2):
            right += 2
        sides = (left, right)
        if any(self.toks[j].kind == "string" for j in sides if 0 <= j < len(self.toks)):
            return True
        return any(self.t(j) in TEXT_RESULTS or self.t(j) in self.string_names() for j in sides)

    def operand_end(self, k):
        """Whether token k can end an operand, so the operator after it is binary."""
        if k < 0:
            return False
        tok = self.toks[k]
        if tok.kind in ("number", "string", "char"):
            return True
        if tok.kind == "ident":
            return tok.text not in KEYWORDS or tok.text in OPERAND_KEYWORDS
        return tok.text in (")", "]") or (tok.text in (">", ">>") and self.tmpl[k])


def _number_mutants(text):
    """Replacements of a numeric literal's text: + 1, - 1 and 0, in its own notation."""
    m = re.fullmatch(r"(0[xX][0-9a-fA-F']+|0[bB][01']+|[0-9][0-9']*)([uUlLzZ]*|_?[A-Za-z_]\w*)", text)
    if m and not re.fullmatch(r"[0-9']*[eE].*", text):
        digits, suffix = m.group(1).replace("'", ""), m.group(2)
        if digits[:2].lower() == "0x":
            value, fmt = int(digits, 16), (lambda v: digits[:2] + format(v, "0%d%s" % (len(digits) - 2,
                                                                                           "X" if digits[2:].isupper() else "x")))
        elif digits[:2].lower() == "0b":
            value, fmt = int(digits, 2), (lambda v: digits[:2] + format(v, "b"))
        elif len(digits) > 1 and digits[0] == "0":
            value, fmt = int(digits, 8), (lambda v: "0" + format(v, "o"))
        else:
            value, fmt = int(digits), str
        unsigned = "u" in suffix.lower() and not suffix.startswith("_")
        out = []
        for v in (value + 1, value - 1, 0):
            if v == value or (v < 0 and unsigned):
                continue
            out.append(f"(-{fmt(-v)}{suffix})" if v < 0 else f"{fmt(v)}{suffix}")
        return out
    m = re.fullmatch(r"([0-9']*\.[0-9']*(?:[eE][+-]?[0-9']+)?|[0-9']+[eE][+-]?[0-9']+)([fFlL]?|_?[A-Za-z_]\w*)", text)
    if not m:
        return []
    value, suffix = float(m.group(1).replace("'", "")), m.group(2)
    out = []
    for v in (value + 1.0, value - 1.0, 0.0):
        if v == value or v != v or abs(v) == float("inf"):
            continue
        body = repr(abs(v))
        if not any(c in body for c in ".e"):
            body += ".0"
        out.append(f"(-{body}{suffix})" if v < 0 else f"{body}{suffix}")
    return out


class _Operators:
    """Turns a parsed file's flags into mutants."""

    def __init__(self, parsed):
        self.p = parsed
        self.out = []

    def add(self, first, last, replacement, operator):
        toks = self.p.toks
        start, end = toks[first].start, toks[last].end
        if self.p.hidden[first] or self.p.hidden[last]:
            return
        col = start - self.p.text.rfind("\n", 0, start)
        self.out.append(Mutant(self.p.path, start, end, replacement, operator, toks[first].line, col,
                               self.p.text[start:end]))

    def mutable(self, k):
        p = self.p
        return p.expr[k] and not p.tmpl[k] and not p.opaque[k] and not p.hidden[k]

    def run(self):
        p = self.p
        for k, tok in enumerate(p.toks):
            if self.mutable(k):
                self.token(k, tok)
        for first, last in p.conditions:
            if not p.opaque[first]:
                self.add(first, last, "!(" + p.text[p.toks[first].start:p.toks[last].end] + ")", "negate")
        for first, last, braceless, kind in p.statements:
            if p.opaque[first]:
                continue
            self.add(first, last, "{}" if braceless else "", kind)
        for k, tok in enumerate(p.toks):
            if tok.text in ("(", "{") and self.mutable(k):
                self.swaps(k)
        return self.out

    def token(self, k, tok):
        p, s = self.p, tok.text
        if tok.kind == "number":
            for r in _number_mutants(s):
                self.add(k, k, r, "constant")
        elif tok.kind == "ident" and s in ("true", "false"):
            self.add(k, k, "false" if s == "true" else "true", "negate")
        elif tok.kind != "punct":
            return
        elif s in RELATIONAL:
            for r in RELATIONAL:
                if r != s:
                    self.add(k, k, r, "relational")
        elif s in ARITHMETIC and p.operand_end(k - 1) and not p.joins_text(k):
            for r in ARITHMETIC:
                if r != s:
                    self.add(k, k, r, "arithmetic")
        elif s in COMPOUND and not p.joins_text(k):
            for r in COMPOUND:
                if r != s:
                    self.add(k, k, r, "arithmetic")
        elif s in ("&&", "||"):
            self.add(k, k, "||" if s == "&&" else "&&", "logical")
        elif s == "!":
            self.add(k, k, "", "negate")

    def swaps(self, k):
        p = self.p
        before = k - 1
        callee = p.is_ident(before) or (p.tmpl[before] and p.t(before) in (">", ">>"))
        if not callee or p.opaque[before]:
            return
        name = before
        if p.tmpl[before]:
            while name > 0 and p.tmpl[name]:
                name -= 1
        if p.t(name) in COMMUTATIVE_CALLEES or p.t(name) in TEXT_CALLEES:
            return
        close = p.match[k]
        args, j = [], k + 1
        while j < close:
            comma = p.find(j, close, {","})
            if comma > j:
                args.append((j, comma - 1))
            j = comma + 1
        for (a0, a1), (b0, b1) in zip(args, args[1:]):
            ta = p.text[p.toks[a0].start:p.toks[a1].end]
            tb = p.text[p.toks[b0].start:p.toks[b1].end]
            if ta == tb or p.kind_of(a0, a1) != p.kind_of(b0, b1):
                continue  # the same argument twice; text or a lambda swapped with another kind
            between = p.text[p.toks[a1].end:p.toks[b0].start]
            self.add(a0, b1, tb + between + ta, "swap")


def mutants_of(path, text):
    """Every mutant of `text` (the contents of `path`), sorted by position; ParseError
    or cpp_tokens.TokenizeError when the file is beyond this parser."""
    parsed = _Parser(path, text)
    try:
        parsed.decl_scope(0, len(parsed.toks))
    except (KeyError, IndexError) as e:
        raise ParseError(f"unexpected structure near token {e}") from e
    found = {m.key(): m for m in _Operators(parsed).run()}
    return [found[k] for k in sorted(found)]
