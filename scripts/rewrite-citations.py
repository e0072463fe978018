#!/usr/bin/env python3
"""Points the code's citations at the repository's own documents.

Comments and docstrings of the *.rs, *.py, *.sh and *.toml files once cited
documents that are not in the repository (`model-spec.md`, `model-spec-3d.md`,
`fmu-interface.md`, "the spec") and issue numbers, which a reader of a clone
cannot follow. This script rewrites them, by patterns and a table (never by line
numbers), to cite docs/model.md (§1 .. §10, §3-D 1 .. §3-D 10, equations such as
(5.3)) and docs/fmu-interface.md (§1 .. §7), and drops the issue numbers.

Run at the repository root:

    python3 scripts/rewrite-citations.py            # rewrite, print every change
    python3 scripts/rewrite-citations.py --check    # change nothing; exit 1 if a
                                                    # citation would change or remains
                                                    # (after the examples below pass)
    python3 scripts/rewrite-citations.py --self-test

Only comments, docstrings and doc comments are rewritten with every rule. A string
literal (program output) is touched only where it cites a document outside the
repository, and then in ASCII ("docs/model.md section 2"), so that what the program
writes does not change encoding. Code is never touched. Running it twice changes
nothing the second time.

Finally every citation it could not rewrite is printed, and the exit status is 1 if
there is any: in code files, a comment, docstring or literal that still cites an
outside document, "the spec", an issue number or a bare section sign; in the
Markdown files (README.md, docs/*.md, any */README.md), a citation of an outside
document (the docs may tell the project's history, issue numbers included).
"""
from __future__ import annotations

import argparse
import io
import os
import re
import subprocess
import sys
import tokenize
from dataclasses import dataclass

CODE_SUFFIXES = (".rs", ".py", ".sh", ".toml")
SKIP_DIRS = {".git", "target", ".venv", "venv", "node_modules", "__pycache__"}

# ---------------------------------------------------------------------------
# Regions: where comments, docstrings and string literals are
# ---------------------------------------------------------------------------


@dataclass
class Region:
    start: int
    end: int
    kind: str  # "comment" (comments, doc comments, docstrings) or "literal"


def rust_regions(text: str) -> list[Region]:
    """Comments and string literals of Rust source (a small lexer: line and
    nested block comments, strings, raw and byte strings, char literals apart
    from lifetimes)."""
    regions: list[Region] = []
    i, n = 0, len(text)

    def ident_char(c: str) -> bool:
        return c.isalnum() or c == "_"

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            regions.append(Region(i, j, "comment"))
            i = j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            regions.append(Region(i, j, "comment"))
            i = j
        elif c in "rbc" and (i == 0 or not ident_char(text[i - 1])):
            m = re.match(r'(?:br|cr|r)(#*)"', text[i:])
            if m:
                close = '"' + m.group(1)
                j = text.find(close, i + m.end())
                j = n if j < 0 else j + len(close)
                regions.append(Region(i, j, "literal"))
                i = j
            elif text.startswith(('b"', 'c"'), i):
                i += 1  # the quote is lexed next
            else:
                i += 1
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            regions.append(Region(i, min(j + 1, n), "literal"))
            i = j + 1
        elif c == "'":
            if i + 1 < n and text[i + 1] == "\\":
                j = text.find("'", i + 2)
                i = n if j < 0 else j + 1
            elif i + 2 < n and text[i + 2] == "'":
                i += 3  # a char literal, '"' included
            else:
                i += 1  # a lifetime or a label
        else:
            i += 1
    return regions


def python_regions(text: str) -> list[Region]:
    """Comments, docstrings (a string that is a whole statement) and the other
    string literals of Python source, from the tokenizer."""
    lines = text.splitlines(keepends=True)
    offsets = [0]
    for line in lines:
        offsets.append(offsets[-1] + len(line))

    def at(pos: tuple[int, int]) -> int:
        return offsets[pos[0] - 1] + pos[1]

    regions: list[Region] = []
    try:
        tokens = list(tokenize.generate_tokens(io.StringIO(text).readline))
    except (tokenize.TokenError, SyntaxError, IndentationError):
        return regions
    statement_start = True
    fstring_start = None
    fstring_depth = 0
    for k, tok in enumerate(tokens):
        name = tokenize.tok_name[tok.type]
        if name == "COMMENT":
            regions.append(Region(at(tok.start), at(tok.end), "comment"))
            continue
        if name == "FSTRING_START":
            if fstring_depth == 0:
                fstring_start = at(tok.start)
            fstring_depth += 1
            continue
        if name == "FSTRING_END":
            fstring_depth -= 1
            if fstring_depth == 0:
                regions.append(Region(fstring_start, at(tok.end), "literal"))
            statement_start = False
            continue
        if fstring_depth:
            continue
        if name == "STRING":
            following = next(
                (t for t in tokens[k + 1:] if tokenize.tok_name[t.type] not in ("NL", "COMMENT")),
                None,
            )
            whole_statement = statement_start and (
                following is None
                or tokenize.tok_name[following.type] in ("NEWLINE", "ENDMARKER")
            )
            kind = "comment" if whole_statement else "literal"
            regions.append(Region(at(tok.start), at(tok.end), kind))
        if name in ("NEWLINE", "INDENT", "DEDENT", "ENCODING"):
            statement_start = True
        elif name not in ("NL", "COMMENT", "STRING"):
            statement_start = False
    return regions


def hash_comment_regions(text: str, shell: bool) -> list[Region]:
    """`#` comments of shell scripts and TOML files: a `#` outside quotes (in a
    shell script, at the start of a word) runs to the end of the line. The
    first line's `#!` is not a comment to rewrite."""
    regions: list[Region] = []
    pos = 0
    triple = None  # TOML multi-line string delimiter when inside one
    for number, line in enumerate(text.splitlines(keepends=True)):
        body = line.rstrip("\n")
        if number == 0 and body.startswith("#!"):
            pos += len(line)
            continue
        quote = None
        j = 0
        while j < len(body):
            c = body[j]
            if triple:
                if body.startswith(triple, j):
                    j += 3
                    triple = None
                else:
                    j += 1
                continue
            if quote:
                if c == "\\" and quote == '"':
                    j += 2
                    continue
                if c == quote:
                    quote = None
                j += 1
                continue
            if not shell and body.startswith(('"""', "'''"), j):
                triple = body[j:j + 3]
                j += 3
                continue
            if c in "\"'":
                quote = c
            elif c == "#" and (not shell or j == 0 or body[j - 1] in " \t;(|&"):
                if not (shell and j > 0 and body[j - 1] == "$"):
                    regions.append(Region(pos + j, pos + len(body), "comment"))
                    break
            j += 1
        pos += len(line)
    return regions


def regions_of(path: str, text: str) -> list[Region]:
    if path.endswith(".rs"):
        return rust_regions(text)
    if path.endswith(".py"):
        return python_regions(text)
    if path.endswith(".sh"):
        return hash_comment_regions(text, shell=True)
    if path.endswith(".toml"):
        return hash_comment_regions(text, shell=False)
    return []


def merged(regions: list[Region], text: str) -> list[Region]:
    """Consecutive line comments joined into one region (only white space
    between them), so that a citation broken over two comment lines is seen whole."""
    out: list[Region] = []
    for r in regions:
        if (
            out
            and out[-1].kind == "comment"
            and r.kind == "comment"
            and text[out[-1].end:r.start].strip() == ""
            and text[out[-1].end:r.start].count("\n") == 1
        ):
            out[-1] = Region(out[-1].start, r.end, "comment")
        else:
            out.append(r)
    return out


# ---------------------------------------------------------------------------
# The rules
# ---------------------------------------------------------------------------

# White space inside a citation: blanks, or a line break with the next comment
# line's prefix (`//`, `///`, `//!`, `#`, or a block comment's `*`).
W = r"(?:[ \t]*\n[ \t]*(?://[/!]?|#|\*(?!/))?[ \t]*|[ \t]+)"
NUM = r"\d+(?:\.\d+)*"
NUMS = rf"{NUM}(?:(?:,{W}|{W}and{W}|{W}to{W}){NUM})*"
SEC = rf"sections?{W}"


def sections(prefix: str, numbers: str, ascii_only: bool) -> str:
    """'docs/model.md §3-D 5 to 8' (or, in a literal, 'docs/model.md section 3-D 5 to 8')."""
    numbers = re.sub(r"\s+", " ", re.sub(W, " ", numbers))
    sign = "section " if ascii_only else "§"
    return f"docs/model.md {sign}{prefix}{numbers}"


@dataclass
class Rule:
    pattern: re.Pattern
    replace: object  # str (a template) or a function of (match, ascii_only)
    in_literals: bool  # also applied to string literals (it cites an outside document)


def rule(pattern: str, replace, in_literals: bool = True, flags: int = 0) -> Rule:
    return Rule(re.compile(pattern, flags), replace, in_literals)


def to_3d(m: re.Match, ascii_only: bool) -> str:
    return sections("3-D ", m.group("n"), ascii_only)


def to_planar(m: re.Match, ascii_only: bool) -> str:
    return sections("", m.group("n"), ascii_only)


def fmu(section: str):
    def replace(m: re.Match, ascii_only: bool) -> str:
        sign = "section " if ascii_only else "§"
        return f"docs/fmu-interface.md {sign}{section}"

    return replace


SPEC_DOC = r"`?(?:\.\./)*(?:shared/)?(?:docs/)?"
# Never the repository's own docs/fmu-interface.md: only a bare name or a path
# into the old shared folder.
FMU_DOC = r"`?(?<![\w/])(?:(?:\.\./)*shared/docs/)?fmu-interface\.md`?"

RULES: list[Rule] = [
    # -- Whole phrases first (the table), where a pattern would say less. --
    rule(
        rf"`?{SPEC_DOC}model-spec-3d\.md`?{W}\(which{W}extends{W}`?{SPEC_DOC}model-spec\.md`?\)",
        "docs/model.md §1 to §10 and §3-D 1 to 10 (the planar model and its extension to 3-D)",
        in_literals=False,
    ),
    rule(rf"\(model-spec-3d,{W}checks{W}of{W}section{W}9\)", "(docs/model.md §3-D 9)", False),
    rule(rf"(?P<a>[Ee]very{W}sectional{W}property{W}of{W})the{W}spec's{W}table",
         r"\g<a>the table of docs/model.md (2.3)", False),
    rule(rf"the{W}spec's{W}parametric{W}head{W}and{W}taper",
         "the parametric head and taper of docs/model.md §2", False),
    rule(rf"gives{W}back{W}the{W}spec's{W}values", "gives back the values of docs/model.md (2.3)", False),
    rule(rf"are{W}the{W}spec's\.", "are those of docs/model.md (2.3).", False),
    rule(rf"Every{W}default{W}is{W}the{W}spec's\.", "Every default is that of docs/model.md.", False),
    rule(rf"bound{W}the{W}spec{W}allows", "bound docs/model.md §7 allows", False),
    rule(rf"same{W}communication{W}point{W}\({FMU_DOC}\)",
         "same communication point (docs/fmu-interface.md §5.6)", False),
    rule(rf"(?P<a>`<CoSimulation>`{W})\({FMU_DOC}\)", r"\g<a>(docs/fmu-interface.md §3.1)", False),
    rule(rf"archive{W}layout{W}of{W}{FMU_DOC}", "archive layout of docs/fmu-interface.md §4", False),
    rule(rf"variable{W}table{W}of{W}{FMU_DOC}", "variable table of docs/fmu-interface.md §2", False),
    rule(rf"section{W}9,{W}check{W}1{W}(?=\")", "section 9.1 ", False),
    rule(rf"law{W}3{W}\(issue{W}12\)", "law 3 (docs/model.md (3.3))", False),
    rule(rf"tabulated{W}body{W}\(issue{W}12\)", "tabulated body (docs/model.md (2.5))", False),
    rule(rf"the{W}head's{W}end,{W}issue{W}12\)", "the head's end, docs/model.md (2.5))", False),
    rule(rf"following{W}issue{W}12,", "following docs/model.md (2.5),", False),
    rule(rf"with{W}issue{W}12's{W}tabulated{W}body", "with the tabulated bodies of §2.4", False),
    rule(rf"byte-identical{W}FMUs{W}\(issue{W}10\)", "byte-identical FMUs (docs/fmu-interface.md §4.3)", False),
    rule(rf"\(issue{W}11:{W}at{W}most{W}3", "(the target: at most 3", False),
    rule(rf"the{W}profile{W}of{W}the{W}issue,", "the set-point profile,", False),
    rule(rf"issue{W}12,?{W}item{W}1\b", "docs/model.md §2.4", False),
    # -- The 3-D model's sections. --
    rule(rf"`?{SPEC_DOC}model-spec-3d(?:\.md)?`?,?{W}{SEC}(?P<n>{NUMS})", to_3d),
    rule(rf"\bspec-3d{W}(?:{SEC})?(?P<n>{NUMS})", to_3d),
    # -- The planar model's sections. --
    rule(rf"`?{SPEC_DOC}model-spec(?:\.md)?`?,?{W}{SEC}(?P<n>{NUMS})", to_planar),
    rule(rf"\b[Mm]odel{W}spec{W}{SEC}(?P<n>{NUMS})", to_planar),
    rule(rf"\b[Ss]pec{W}{SEC}(?P<n>{NUMS})", to_planar),
    # -- The FMU's interface, by the old page's headings. --
    rule(rf"{FMU_DOC},?{W}\"Outputs\"", fmu("2.4")),
    rule(rf"{FMU_DOC},?{W}\"Archive\"", fmu("4")),
    rule(rf"{FMU_DOC},?{W}\"Behaviour{W}of{W}the{W}C{W}API\"", fmu("5")),
    rule(rf"{FMU_DOC},?{W}\"Variables\"", fmu("2")),
    rule(rf"{FMU_DOC},?{W}\"modelDescription\.xml\"", fmu("3")),
    rule(FMU_DOC, lambda m, a: "docs/fmu-interface.md"),
    # -- What is left of the old documents' names. --
    rule(rf"`?{SPEC_DOC}model-spec-3d(?:\.md)?`?", "docs/model.md (§3-D)", False),
    rule(rf"`?{SPEC_DOC}model-spec(?:\.md)?`?", "docs/model.md", False),
    rule(r"\bthe spec's\b", "docs/model.md's", False),
    rule(r"\b[Tt]he spec\b", "docs/model.md", False),
    # -- Issue numbers: the reference goes, the sentence stays. --
    rule(rf"{W}?\(issues?{W}#?\d+(?:,?{W}items?{W}\d+(?:{W}and{W}\d+)?)?\)", "", False),
    rule(rf"\(issues?{W}#?\d+(?:,?{W}items?{W}\d+)?[:;,]{W}", "(", False),
    rule(rf",{W}issues?{W}#?\d+(?:,?{W}items?{W}\d+)?(?=[),;])", "", False),
    # -- Tidying what the rules above wrote. --
    rule(r"docs/model\.md (§[^,;)]*?), docs/model\.md §", r"docs/model.md \1, §", False),
    rule(r"docs/model\.md (section [^,;)]*?), docs/model\.md section ", r"docs/model.md \1, section "),
]

# What must not remain. Anywhere in code files (comments, docstrings and
# literals): a document outside the repository.
OUTSIDE_DOCS = r"model-spec|spec-3d|shared/docs|shared/reference|published-swimming|(?<![\w/])fmu-interface\.md"
REMAINING_LITERAL = re.compile(OUTSIDE_DOCS)
# In comments and docstrings also "the spec", an issue number, a bare section sign.
REMAINING_COMMENT = re.compile(
    OUTSIDE_DOCS + r"|\b[Ss]pec\b|\b[Ss]pec's\b|\b[Ii]ssues?\s*#?\d+|\b(?:the|this|that) issue\b|§"
)
# A section sign is fine where it follows one of the repository's documents.
IN_REPO_SECTION = re.compile(
    rf"docs/(?:model|fmu-interface)\.md(?:'s)?{W}(?:\(\S*\){W})?(?:§[^,;)\n]*"
    rf"(?:(?:,|{W}and|{W}to){W}§[^,;)\n]*)*)"
)
# In Markdown: only documents outside the repository.
REMAINING_MD = re.compile(r"model-spec|spec-3d|shared/docs|shared/reference|published-swimming")


# ---------------------------------------------------------------------------
# Rewriting
# ---------------------------------------------------------------------------


def keep_line_breaks(original: str, replacement: str) -> str:
    """A citation broken over comment lines stays broken: the first line
    break (with the next line's comment prefix) goes where the replacement's
    last blank is, or after it."""
    m = re.search(r"[ \t]*\n[ \t]*(?://[/!]?|#|\*(?!/))?[ \t]*", original)
    if not m or "\n" in replacement:
        return replacement
    joint = m.group(0)
    cut = replacement.rfind(" ")
    if cut < 0:
        return replacement + joint if replacement else joint
    return replacement[:cut] + joint + replacement[cut + 1:]


def apply_rules(text: str, ascii_only: bool, literal: bool) -> str:
    for r in RULES:
        if literal and not r.in_literals:
            continue

        def substitute(m: re.Match, r: Rule = r) -> str:
            if callable(r.replace):
                new = r.replace(m, ascii_only)
            else:
                new = m.expand(r.replace)
            if ascii_only:
                new = new.replace("§", "section ")
            return keep_line_breaks(m.group(0), new)

        text = r.pattern.sub(substitute, text)
    return text


def rewrite(path: str, text: str) -> str:
    regions = merged(regions_of(path, text), text)
    out, last = [], 0
    for r in regions:
        out.append(text[last:r.start])
        chunk = text[r.start:r.end]
        literal = r.kind == "literal"
        if literal and not REMAINING_LITERAL.search(chunk):
            out.append(chunk)
        else:
            new = apply_rules(chunk, ascii_only=literal, literal=literal)
            emptied = re.fullmatch(r"(?:#|//[/!]?)[ \t]*", new) and new != chunk
            line_start = text.rfind("\n", 0, r.start) + 1
            trailing = text[line_start:r.start].strip() != ""
            if emptied and trailing:
                # A trailing comment that was only a citation goes, with its blanks.
                out[-1] = out[-1].rstrip(" \t")
                new = ""
            out.append(new)
        last = r.end
    out.append(text[last:])
    return "".join(out)


def remaining(path: str, text: str) -> list[tuple[int, str]]:
    """(line number, line) of every citation left."""
    found = []
    if path.endswith(".md"):
        for number, line in enumerate(text.splitlines(), 1):
            if REMAINING_MD.search(line):
                found.append((number, line.strip()))
        return found
    lines = text.splitlines()
    for r in merged(regions_of(path, text), text):
        chunk = text[r.start:r.end]
        blank = lambda m: re.sub(r"[^\n]", " ", m.group(0))  # noqa: E731 (keeps offsets)
        cleaned = IN_REPO_SECTION.sub(blank, chunk)
        pattern = REMAINING_LITERAL if r.kind == "literal" else REMAINING_COMMENT
        first_line = text.count("\n", 0, r.start) + 1
        for m in pattern.finditer(cleaned):
            number = first_line + cleaned.count("\n", 0, m.start())
            found.append((number, lines[number - 1].strip()))
    return sorted(set(found))


def diff_lines(old: str, new: str) -> list[tuple[int, str, str]]:
    """Changed lines as (line number, old, new); rewrites keep the line count."""
    a, b = old.splitlines(), new.splitlines()
    if len(a) != len(b):
        return [(0, "(line count changed)", "")]
    return [(i + 1, x, y) for i, (x, y) in enumerate(zip(a, b)) if x != y]


def files(root: str) -> list[str]:
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--cached", "--others", "--exclude-standard"],
            cwd=root, capture_output=True, text=True, check=True,
        ).stdout.splitlines()
    except (OSError, subprocess.CalledProcessError):
        listed = []
        for directory, subdirs, names in os.walk(root):
            subdirs[:] = [d for d in subdirs if d not in SKIP_DIRS]
            listed += [os.path.relpath(os.path.join(directory, n), root) for n in names]
    keep = []
    for p in sorted(set(listed)):
        if any(part in SKIP_DIRS for part in p.split("/")):
            continue
        if p.endswith(CODE_SUFFIXES) or p.endswith(".md"):
            if os.path.isfile(os.path.join(root, p)):
                keep.append(p)
    return keep


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 if a citation would be rewritten or remains")
    parser.add_argument("--self-test", action="store_true", help="run the built-in examples")
    parser.add_argument("--root", default=".", help="the repository root (default: .)")
    args = parser.parse_args(argv)
    if args.self_test:
        return self_test()
    if args.check:
        # The rules themselves are checked first: a broken table fails the check.
        quiet = io.StringIO()
        real, sys.stdout = sys.stdout, quiet
        try:
            status = self_test()
        finally:
            sys.stdout = real
        if status:
            print(quiet.getvalue(), end="")
            return 1
    this = os.path.relpath(os.path.abspath(__file__), os.path.abspath(args.root))
    changed, left = 0, []
    for path in files(args.root):
        if path == this or path.endswith("/rewrite-citations.py"):
            continue  # this script's own tables and examples
        full = os.path.join(args.root, path)
        with open(full, encoding="utf-8") as f:
            text = f.read()
        new = text if path.endswith(".md") else rewrite(path, text)
        if new != text:
            for number, old_line, new_line in diff_lines(text, new):
                changed += 1
                print(f"{path}:{number}:\n  - {old_line.strip()}\n  + {new_line.strip()}")
            if not args.check:
                with open(full, "w", encoding="utf-8") as f:
                    f.write(new)
        left += [(path, n, line) for n, line in remaining(path, new)]
    verb = "would change" if args.check else "changed"
    print(f"\n{verb} {changed} line(s)")
    if left:
        print(f"{len(left)} citation(s) not rewritten (cite docs/model.md or docs/fmu-interface.md instead):")
        for path, n, line in left:
            print(f"  {path}:{n}: {line}")
    else:
        print("no citation of a document outside the repository or of an issue number is left")
    return 1 if left or (args.check and changed) else 0


# ---------------------------------------------------------------------------
# Examples (--self-test)
# ---------------------------------------------------------------------------

EXAMPLES = [
    ("a.rs", "//! Fluid loads (spec section 5, spec-3d section 5): reactive\n",
     "//! Fluid loads (docs/model.md §5, §3-D 5): reactive\n"),
    ("a.rs", "    /// model satisfies to round-off (spec-3d sections 8, 9.4), so\n",
     "    /// model satisfies to round-off (docs/model.md §3-D 8, 9.4), so\n"),
    ("a.rs", "//! The balance of spec-3d sections 5 to 8 for a body\n",
     "//! The balance of docs/model.md §3-D 5 to 8 for a body\n"),
    ("a.rs", "    /// energy balance dKE/dt + P_f - P_g (spec-3d 9.4).\n",
     "    /// energy balance dKE/dt + P_f - P_g (docs/model.md §3-D 9.4).\n"),
    ("a.rs", "    /// -(1/2) rho P (this / h) v1 (spec\n    /// section 5).\n",
     "    /// -(1/2) rho P (this / h) v1 (docs/model.md\n    /// §5).\n"),
    ("a.rs", "//! The .fmu archive (fmu-interface.md, \"Archive\"): a zip\n",
     "//! The .fmu archive (docs/fmu-interface.md §4): a zip\n"),
    ("a.rs", "//! reports (fmu-interface.md \"Outputs\", spec-3d section 10), in\n",
     "//! reports (docs/fmu-interface.md §2.4, docs/model.md §3-D 10), in\n"),
    ("a.rs", "//! Load (issue 5, item 4): 64 instances\n", "//! Load: 64 instances\n"),
    ("a.rs", "//! Speed (issue 9: the targets in docs/speed-baseline.md), the\n",
     "//! Speed (the targets in docs/speed-baseline.md), the\n"),
    ("a.rs", "//! `body.profile` (issue 12 item 1): the String\n",
     "//! `body.profile` (docs/model.md §2.4): the String\n"),
    ("a.rs", "    // Spec section 9: N = 100 within 0.5 % of N = 800.\n",
     "    // docs/model.md §9: N = 100 within 0.5 % of N = 800.\n"),
    ("a.rs", "//! The checks of model-spec-3d.md section 9 (the planar\n",
     "//! The checks of docs/model.md §3-D 9 (the planar\n"),
    ("a.rs", "//! cycle averages are stabilised (model spec section 8: the\n",
     "//! cycle averages are stabilised (docs/model.md §8: the\n"),
    # What is already rewritten stays as it is.
    ("a.rs", "//! the archive layout of docs/fmu-interface.md §4, and (docs/model.md §3-D 9.1)\n",
     "//! the archive layout of docs/fmu-interface.md §4, and (docs/model.md §3-D 9.1)\n"),
    ("a.rs", "//! The variable table of ../shared/docs/fmu-interface.md. Value\n",
     "//! The variable table of docs/fmu-interface.md §2. Value\n"),
    # Code and literals that cite nothing stay as they are; a lifetime is no char literal.
    ("a.rs", "fn f<'a>(x: &'a str) -> &'a str { \"issue 12\" } // see spec section 2\n",
     "fn f<'a>(x: &'a str) -> &'a str { \"issue 12\" } // see docs/model.md §2\n"),
    ("a.rs", "let s = r#\"model-spec.md section 2 \"# ; // ok\n",
     "let s = r#\"docs/model.md section 2 \"# ; // ok\n"),
    ("a.rs", "let s = \"spec section 2, issue 12\"; // a literal citing no document stays\n",
     "let s = \"spec section 2, issue 12\"; // a literal citing no document stays\n"),
    ("a.rs", "let c = '\"'; // spec section 3\n", "let c = '\"'; // docs/model.md §3\n"),
    ("a.py", '"""model-spec.md section 2: half-ellipsoid head."""\nx = 1  # spec-3d section 1\n',
     '"""docs/model.md §2: half-ellipsoid head."""\nx = 1  # docs/model.md §3-D 1\n'),
    ("a.py", 'write("body of docs/model-spec.md section 2", rows)\n',
     'write("body of docs/model.md section 2", rows)\n'),
    ("a.py", 'print("issue 12 item 1")  # (issue 10, item 5)\n', 'print("issue 12 item 1")\n'),
    ("a.sh", "#!/bin/sh\n# Memory check (issue 5, item 2): compiles\necho \"$#\" # x\n",
     "#!/bin/sh\n# Memory check: compiles\necho \"$#\" # x\n"),
    ("a.toml", "[body]  # m, kg/m3 (model-spec section 2)\nname = \"a # b\"\n",
     "[body]  # m, kg/m3 (docs/model.md §2)\nname = \"a # b\"\n"),
]


def self_test() -> int:
    failures = 0
    for path, before, expected in EXAMPLES:
        got = rewrite(path, before)
        again = rewrite(path, got)
        if got != expected or again != got:
            failures += 1
            print(f"FAIL {path}: {before!r}\n  expected {expected!r}\n  got      {got!r}\n  again    {again!r}")
        left = remaining(path, got)
        if left:
            failures += 1
            print(f"FAIL {path}: left {left} in {got!r}")
    print(f"{len(EXAMPLES) - failures} of {len(EXAMPLES)} examples pass")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
