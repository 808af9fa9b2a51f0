#!/usr/bin/env python3
"""Checks that what the repository cites is in the repository.

Usage: check_docs.py [REPO_ROOT]     (default: the checkout this file lies in)

Files scanned: every file git lists (tracked, and untracked ones git does not ignore); outside a
git checkout, every file under REPO_ROOT except build*/ folders, results/ outputs and .git/.
Binary files are skipped. Checks:

  (a) Every docs/<name> path cited anywhere exists; a section reference (docs/<name>.md §N)
      names a numbered heading ("## N. ...") of that document.
  (b) docs/PAPER.md: every file, symbol, test and config its tables name exists (the syntax is
      documented at the top of docs/PAPER.md), and every section, equation, figure and table of
      the paper has a row. Every repository path README.md and docs/*.md put in backticks
      (`src/...`, `tests/...`, `benchmarks/...`, ...) exists.
  (c) References to documents: a "pitfall N" has docs/BUILDING.md on its line or the line before,
      and N is in the numbered list of docs/BUILDING.md; a document of docs/ is cited as
      docs/<NAME>.md (not <NAME>.md, <NAME> §N, or in a folder other than docs/); the old name of the
      build notes never appears; issue numbers never appear (the history of issues belongs in
      commit messages, not in files); no document is cited from the shared folder beside the
      checkout (../shared/meshes, the default dataset folder, is data and allowed).

Prints FILE:LINE: reason for each offence; exits 1 if there is any, 0 otherwise (2: bad usage).
Standard library only; runs in well under a second.
"""

import os
import re
import subprocess
import sys

TEXT_LIMIT = 4 << 20  # bytes read of one file

# ---------------------------------------------------------------------------------------------
# Files


def git_files(root):
    """Files git lists under root (tracked + untracked not ignored), or None outside a checkout."""
    try:
        top = subprocess.run(["git", "-C", root, "rev-parse", "--show-toplevel"], capture_output=True,
                             timeout=20)
        if top.returncode != 0:
            return None
        if os.path.realpath(top.stdout.decode("utf-8", "replace").strip()) != os.path.realpath(root):
            return None  # root is a folder inside some other repository: walk it instead
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                             capture_output=True, timeout=20)
        if out.returncode != 0:
            return None
    except (OSError, subprocess.SubprocessError):
        return None
    names = out.stdout.decode("utf-8", "surrogateescape").split("\0")
    return sorted({n for n in names if n and os.path.isfile(os.path.join(root, n))})


def walked_files(root):
    """Every file under root except what .gitignore leaves out of a checkout."""
    found = []
    for folder, dirs, files in os.walk(root):
        rel = os.path.relpath(folder, root)
        rel = "" if rel == "." else rel.replace(os.sep, "/") + "/"
        keep = []
        for d in sorted(dirs):
            if d in (".git", "__pycache__") or (rel == "" and d.startswith("build")):
                continue
            if rel == "results/" and d != "baseline":
                continue
            keep.append(d)
        dirs[:] = keep
        for f in sorted(files):
            if f.endswith(".swp") or f.endswith(".pyc"):
                continue
            found.append(rel + f)
    return found


def read_text(root, rel):
    """The file's text, or None for a binary or unreadable file."""
    try:
        with open(os.path.join(root, rel), "rb") as f:
            data = f.read(TEXT_LIMIT)
    except OSError:
        return None
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", "replace")


# ---------------------------------------------------------------------------------------------
# What the documents hold


def numbered_items(text):
    """Numbers of a Markdown document's top-level numbered list items ("1. ...")."""
    return {int(m.group(1)) for m in re.finditer(r"(?m)^(\d+)\.\s", text)}


def numbered_headings(text):
    """Numbers of a Markdown document's numbered headings ("## 4. The View")."""
    return {m.group(1) for m in re.finditer(r"(?m)^#{1,6}\s+(\d+)[.\s]", text)}


TEST_RE = re.compile(r"\bTEST(?:_F|_P)?\s*\(\s*([A-Za-z_]\w*)\s*,\s*([A-Za-z_]\w*)\s*\)")


def gtests(texts):
    """Every Suite.Name of TEST, TEST_F and TEST_P under tests/."""
    found = set()
    for rel, text in texts.items():
        if rel.startswith("tests/") and rel.endswith((".cpp", ".cc", ".hpp", ".h")):
            found.update(m.group(1) + "." + m.group(2) for m in TEST_RE.finditer(text))
    return found


# ---------------------------------------------------------------------------------------------
# (a) docs/ paths and their sections

DOCS_PATH_RE = re.compile(r"(?<![\w.\-/])(?:\.\./)*(docs/[\w./\-]*[\w/\-])")
SECTION_RE = re.compile(r"\s*,?\s*§\s*([0-9]+|[^\s\d][\w-]*)")


def check_docs_paths(root, rel, text, headings, offences):
    for lineno, line in enumerate(text.splitlines(), 1):
        for m in DOCS_PATH_RE.finditer(line):
            path = m.group(1)
            if not os.path.exists(os.path.join(root, path)):
                offences.append((rel, lineno, f"cites {path}, which is not in the repository"))
                continue
            if not path.endswith(".md"):
                continue
            s = SECTION_RE.match(line, m.end())
            if not s:
                continue
            section = s.group(1)
            if not section.isdigit():
                offences.append((rel, lineno, f"cites {path} §{section}: cite a section by its number"))
            elif section not in headings.get(path, set()):
                offences.append((rel, lineno, f"cites {path} §{section}, which has no section {section}"))


# ---------------------------------------------------------------------------------------------
# (c) references to documents and to issues

PITFALL_RE = re.compile(r"(?i)\bpitfalls?\s+(\d+)")
ISSUE_RE = re.compile(r"(?i)\bissues?\s*#?\s*\d+|\bissue\s*\"")
NOTES_RE = re.compile(r"(?i)\bbuild[-_]notes\b")
SHARED_DOC_RE = re.compile(r"(?:\.\./)*\bshared/[A-Z][\w.\-]*")
# The architecture document's stem, in lower case: any spelling of it that is a reference (its
# upper-case name, a .md, a §) must be the docs/ path; the word in prose is fine.
ARCH = "design"
ARCH_WORD_RE = re.compile(r"(?i)\b" + ARCH + r"\b(\.md)?(\s*§)?")
# Lines worth the rules above: any of their keywords, or a § or .md reference.
CANDIDATE_RE = re.compile(r"(?i)pitfall|issue|build[-_]notes|shared/|" + ARCH + r"|§|\.md\b")


def doc_reference_re(stems):
    """<NAME>.md or <NAME> §N for the documents of docs/, whatever folder precedes them."""
    names = "|".join(sorted(re.escape(s) for s in stems))
    return re.compile(r"(?<![\w.\-])((?:[\w.\-]+/)*)(" + names + r")(\.md\b|\s*§)")


def check_references(rel, lines, doc_ref_re, pitfalls, offences):
    for i, line in enumerate(lines):
        if not CANDIDATE_RE.search(line):
            continue  # nothing any rule below could match
        lineno = i + 1
        for m in PITFALL_RE.finditer(line):
            before = line[:m.start()] + "\n" + (lines[i - 1] if i > 0 else "")
            n = int(m.group(1))
            if "docs/BUILDING.md" not in before:
                offences.append((rel, lineno,
                                 f"'{m.group(0)}' without docs/BUILDING.md on its line or the line before"))
            elif n not in pitfalls:
                offences.append((rel, lineno, f"'{m.group(0)}': docs/BUILDING.md has no pitfall {n}"))
        for m in ISSUE_RE.finditer(line):
            offences.append((rel, lineno,
                             f"'{m.group(0)}': an issue reference (say what the code does, not its history)"))
        for m in NOTES_RE.finditer(line):
            offences.append((rel, lineno,
                             f"'{m.group(0)}': a document the repository does not have (docs/BUILDING.md)"))
        for m in SHARED_DOC_RE.finditer(line):
            offences.append((rel, lineno, f"'{m.group(0)}': a document outside the repository (cite docs/ or a paper)"))
        for m in doc_ref_re.finditer(line):
            folder, name, tail = m.group(1), m.group(2), m.group(3)
            if folder.rstrip("/").split("/")[-1:] == ["docs"] and tail == ".md":
                continue
            offences.append((rel, lineno, f"'{m.group(0).strip()}': cite it as docs/{name}.md"))
        for m in ARCH_WORD_RE.finditer(line):
            word = m.group(0)
            if not (m.group(1) or m.group(2) or word.startswith(ARCH.upper())):
                continue  # the word in prose
            if line[max(0, m.start() - 5):m.start()] == "docs/" and line.startswith(ARCH.upper() + ".md", m.start()):
                continue
            if doc_ref_re.match(line, max(0, m.start())):
                continue  # reported above
            offences.append((rel, lineno, f"'{word.strip()}': cite the architecture as docs/{ARCH.upper()}.md"))


# ---------------------------------------------------------------------------------------------
# (b) docs/PAPER.md; and the paths the documents name

PAPER_ITEMS = (
    [f"§{s}" for s in ("I", "II", "III", "III-A", "III-B", "IV", "V", "V-A", "V-B", "VI")]
    + [f"Eq. {n}" for n in range(1, 5)]
    + [f"Fig. {n}" for n in range(1, 9)]
    + ["Table I", "Table II"]
)
REPO_PATH_RE = re.compile(r"^(?:src|tests|benchmarks|docs|cmake|scripts|datasets|fuzz|results/baseline)/[\w./\-*]*$")
IDENT_RE = re.compile(r"^[A-Za-z_]\w*(?:::[A-Za-z_~]\w*)*$")
SUITE_NAME_RE = re.compile(r"^[A-Za-z_]\w*\.[A-Za-z_]\w*$")
CONFIG_KEY_RE = re.compile(r"^[a-z_][\w.]*$")


def check_document_paths(root, rel, text, offences):
    """Every repository path a document (README.md, docs/*.md) puts in backticks exists."""
    for lineno, line in enumerate(text.splitlines(), 1):
        if "`" not in line:
            continue
        for path in ticked(line):  # a whole backticked path; examples with more in them are text
            if REPO_PATH_RE.match(path) and "*" not in path and not os.path.exists(os.path.join(root, path)):
                offences.append((rel, lineno, f"names {path}, which is not in the repository"))


def cells_of(line):
    """Cells of a Markdown table row (no '|' inside cells)."""
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|"):
        s = s[:-1]
    return [c.strip() for c in s.split("|")]


def ticked(cell):
    return re.findall(r"`([^`]+)`", cell)


def word_in(symbol, text):
    return all(re.search(r"(?<![\w])" + re.escape(part) + r"(?![\w])", text) for part in symbol.split("::"))


def check_paper(root, texts, tests, config_keys, offences):
    rel = "docs/PAPER.md"
    text = texts.get(rel)
    if text is None:
        offences.append((rel, 0, "missing: the map from the paper to the code"))
        return
    lines = text.splitlines()
    header = None
    covered = set()
    for i, line in enumerate(lines):
        lineno = i + 1
        if not line.lstrip().startswith("|"):
            header = None
            continue
        cells = cells_of(line)
        if all(re.fullmatch(r":?-{3,}:?", c) for c in cells if c):
            continue  # the alignment row
        if header is None:
            header = [c.lower() for c in cells]
            continue
        row = dict(zip(header, cells))
        if "file" not in row or "symbol" not in row:
            continue
        first = cells[0]
        for item in PAPER_ITEMS:
            if re.search(r"(?<![\w-])" + re.escape(item) + r"(?![\w-])", first):
                covered.add(item)
        files = ticked(row.get("file", ""))
        symbols = ticked(row.get("symbol", ""))
        for f in files:
            if not REPO_PATH_RE.match(f) or not os.path.isfile(os.path.join(root, f)):
                offences.append((rel, lineno, f"file `{f}` is not a file of the repository"))
        if symbols and len(files) != 1:
            offences.append((rel, lineno, f"a row with symbols names exactly one file ({len(files)} named)"))
        elif symbols:
            source = texts.get(files[0])
            if source is None and os.path.isfile(os.path.join(root, files[0])):
                source = read_text(root, files[0]) or ""
            for s in symbols:
                if not IDENT_RE.match(s):
                    offences.append((rel, lineno, f"symbol `{s}` is not an identifier"))
                elif source is not None and not word_in(s, source):
                    offences.append((rel, lineno, f"symbol `{s}` does not occur in {files[0]}"))
        for t in ticked(row.get("test", "")):
            if not SUITE_NAME_RE.match(t):
                offences.append((rel, lineno, f"test `{t}` is not Suite.Name"))
            elif t not in tests:
                offences.append((rel, lineno, f"test `{t}`: no TEST(...) of that name under tests/"))
        for c in ticked(row.get("config", "")):
            if c.endswith((".yaml", ".yml")):
                if not c.startswith("benchmarks/") or not os.path.isfile(os.path.join(root, c)):
                    offences.append((rel, lineno, f"config `{c}` is not a file of benchmarks/"))
            elif not CONFIG_KEY_RE.match(c) or c not in config_keys:
                offences.append((rel, lineno, f"config key `{c}` is not a key of docs/CONFIG.md"))
    for item in PAPER_ITEMS:
        if item not in covered:
            offences.append((rel, 0, f"the paper's {item} has no row (first column)"))


# ---------------------------------------------------------------------------------------------


def main(argv):
    if len(argv) > 2 or (len(argv) == 2 and argv[1] in ("-h", "--help")):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = os.path.abspath(argv[1] if len(argv) == 2 else os.path.join(os.path.dirname(__file__), "..", ".."))
    if not os.path.isdir(root):
        print(f"check_docs.py: {root} is not a folder", file=sys.stderr)
        return 2
    files = git_files(root)
    if files is None:
        files = walked_files(root)
    texts = {}
    for rel in files:
        t = read_text(root, rel)
        if t is not None:
            texts[rel] = t

    building = texts.get("docs/BUILDING.md") or read_text(root, "docs/BUILDING.md") or ""
    pitfalls_section = building.split("## Pitfalls", 1)[-1].split("\n## ", 1)[0]
    pitfalls = numbered_items(pitfalls_section)
    docs = sorted(f for f in os.listdir(os.path.join(root, "docs")) if f.endswith(".md")) \
        if os.path.isdir(os.path.join(root, "docs")) else []
    headings = {"docs/" + d: numbered_headings(texts.get("docs/" + d) or read_text(root, "docs/" + d) or "")
                for d in docs}
    stems = {d[:-3] for d in docs if d[:-3].isupper()} | {ARCH.upper()}
    doc_ref_re = doc_reference_re(stems)
    config_text = texts.get("docs/CONFIG.md") or ""
    config_keys = set(re.findall(r"`([^`\s]+)`", config_text))

    offences = []
    for rel, text in texts.items():
        check_docs_paths(root, rel, text, headings, offences)
        check_references(rel, text.splitlines(), doc_ref_re, pitfalls, offences)
        if rel == "README.md" or (rel.startswith("docs/") and rel.endswith(".md")):
            check_document_paths(root, rel, text, offences)
    check_paper(root, texts, gtests(texts), config_keys, offences)

    for rel, lineno, reason in sorted(set(offences)):
        print(f"{rel}:{lineno}: {reason}")
    if offences:
        print(f"check_docs.py: {len(set(offences))} offence(s) in {len({o[0] for o in offences})} file(s)",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
