"""A small C++ tokenizer for drawing mutants: enough of the lexical grammar that an operator
is never found inside a comment, a string, a character literal or a preprocessor line.

Comments are dropped; a preprocessor directive (with its continuation lines) is one `pp`
token; string and character literals (with their prefixes, raw strings and user-defined
suffixes) are one token each; numbers follow the pp-number grammar (digit separators,
exponents, suffixes). Punctuators are matched longest first, so `->`, `<<`, `>>`, `::`,
`<=` and `&&` are one token each; whether a `<` opens a template is decided later, from
the tokens around it (mutation/sites.py).
"""
from dataclasses import dataclass

PUNCTUATORS = sorted(
    """>>= <<= <=> ->* ... :: -> ++ -- << >> <= >= == != && || += -= *= /= %= &= |= ^= .* ##
       { } [ ] ( ) ; : ? . , + - * / % ^ & | ~ ! = < > #""".split(),
    key=len, reverse=True)

STRING_PREFIXES = ("u8", "u", "U", "L")


@dataclass(frozen=True)
class Token:
    kind: str   # ident, number, string, char, punct, pp
    text: str
    start: int  # offset of the first character in the source text
    end: int    # offset one past the last character
    line: int   # 1-based line of the first character


class TokenizeError(ValueError):
    pass


def _ident_char(c):
    return c.isalnum() or c == "_"


class _Scanner:
    def __init__(self, text):
        self.s = text
        self.n = len(text)
        self.i = 0
        self.line = 1
        self.tokens = []
        self.line_start = True  # nothing but whitespace since the last newline

    def emit(self, kind, start):
        text = self.s[start:self.i]
        self.tokens.append(Token(kind, text, start, self.i, self.line - text.count("\n")))

    def peek(self, k=0):
        j = self.i + k
        return self.s[j] if j < self.n else ""

    def skip_line_comment(self):
        while self.i < self.n and self.s[self.i] != "\n":
            self.i += 1

    def skip_block_comment(self):
        end = self.s.find("*/", self.i + 2)
        if end < 0:
            raise TokenizeError(f"line {self.line}: unterminated comment")
        self.line += self.s.count("\n", self.i, end)
        self.i = end + 2

    def preprocessor(self):
        start = self.i
        while self.i < self.n:
            c = self.s[self.i]
            if c == "\n":
                if self.s[self.i - 1] != "\\":
                    break
                self.line += 1
            elif c == "/" and self.peek(1) == "*":
                self.skip_block_comment()
                continue
            elif c == "/" and self.peek(1) == "/":
                self.skip_line_comment()
                break
            self.i += 1
        self.emit("pp", start)

    def quoted(self, quote, start):
        """From the opening quote at self.i to one past the closing one, then any suffix."""
        self.i += 1
        while True:
            if self.i >= self.n or self.s[self.i] == "\n":
                raise TokenizeError(f"line {self.line}: unterminated {quote} literal")
            c = self.s[self.i]
            if c == "\\":
                self.i += 2
                continue
            self.i += 1
            if c == quote:
                break
        while self.i < self.n and _ident_char(self.s[self.i]):
            self.i += 1  # a user-defined literal's suffix: "text"s, 'c'_x
        self.emit("string" if quote == '"' else "char", start)

    def raw_string(self, start):
        """R"delim( ... )delim", self.i at the opening quote."""
        paren = self.s.find("(", self.i)
        if paren < 0:
            raise TokenizeError(f"line {self.line}: bad raw string")
        closing = ")" + self.s[self.i + 1:paren] + '"'
        end = self.s.find(closing, paren)
        if end < 0:
            raise TokenizeError(f"line {self.line}: unterminated raw string")
        self.line += self.s.count("\n", self.i, end)
        self.i = end + len(closing)
        while self.i < self.n and _ident_char(self.s[self.i]):
            self.i += 1
        self.emit("string", start)

    def identifier(self):
        start = self.i
        while self.i < self.n and _ident_char(self.s[self.i]):
            self.i += 1
        word = self.s[start:self.i]
        nxt = self.peek()
        if nxt == '"' and word in tuple(p + "R" for p in STRING_PREFIXES) + ("R",):
            self.raw_string(start)
        elif nxt in ('"', "'") and word in STRING_PREFIXES:
            self.quoted(nxt, start)
        else:
            self.emit("ident", start)

    def number(self):
        start = self.i
        self.i += 1
        while self.i < self.n:
            c = self.s[self.i]
            if c in "eEpP" and self.peek(1) in ("+", "-") and not self.s[start:self.i].lower().startswith("0x"):
                self.i += 2
            elif c in "pP" and self.peek(1) in ("+", "-"):
                self.i += 2
            elif _ident_char(c) or c == ".":
                self.i += 1
            elif c == "'" and _ident_char(self.peek(1)):
                self.i += 2  # digit separator
            else:
                break
        self.emit("number", start)

    def punctuator(self):
        start = self.i
        for p in PUNCTUATORS:
            if self.s.startswith(p, self.i):
                self.i += len(p)
                self.emit("punct", start)
                return
        raise TokenizeError(f"line {self.line}: unexpected character {self.s[self.i]!r}")

    def run(self):
        while self.i < self.n:
            c = self.s[self.i]
            if c == "\n":
                self.line += 1
                self.i += 1
                self.line_start = True
                continue
            if c in " \t\r\f\v":
                self.i += 1
                continue
            if c == "\\" and self.peek(1) == "\n":
                self.i += 1  # a line continuation outside a directive
                continue
            if c == "/" and self.peek(1) == "/":
                self.skip_line_comment()
                continue
            if c == "/" and self.peek(1) == "*":
                self.skip_block_comment()
                continue
            at_line_start, self.line_start = self.line_start, False
            if c == "#" and at_line_start:
                self.preprocessor()
            elif c.isalpha() or c == "_":
                self.identifier()
            elif c.isdigit() or (c == "." and self.peek(1).isdigit()):
                self.number()
            elif c in ('"', "'"):
                self.quoted(c, self.i)
            else:
                self.punctuator()
        return self.tokens


def tokenize(text):
    """The tokens of C++ source `text` (comments dropped), or TokenizeError."""
    return _Scanner(text).run()
