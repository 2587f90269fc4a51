"""The documentation names only what exists.

Every Markdown link of the README and docs/ leads to a file (and heading) of the tree;
every repository path they name in code (`src/…`, `scenes/….json`, `tools/…`, …) exists;
every `build/NAME` is a target of CMakeLists.txt; every flag given to a `taskff`
subcommand is one of that subcommand's `--help`; and the synopsis of docs/cli.md lists
exactly the flags of each subcommand's `--help`, and every subcommand; a block a page
marks as `taskff list X`'s output is what the program prints; and a results page
(docs/results/) quotes in its prose only numbers of its own tables: every R it quotes
("R = 91.5", "R_3 25.3") and every estimate with its interval ("1.44 [1.36, 1.56]") is a
number of a table on that page, at the precision the prose shows.

    python3 tests/docs_test.py --tool build/taskff --root .
"""
from __future__ import annotations

import argparse
import decimal
import glob
import os
import re
import subprocess
import sys
from typing import Dict, Iterator, List, Set, Tuple

PREFIXES = ("src/", "learners/", "scenes/", "tests/", "tools/", "models/", "docs/", ".ci/")
TOP_FILES = {"README.md", "CHANGELOG.md", "CMakeLists.txt", "CMakePresets.json",
             "pyproject.toml", "setup.py", ".clang-format", ".gitignore"}
FLAG = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")
SUBCOMMAND = re.compile(r"\btaskff (run|compare|sweep|collect|eval|simulate|render|report|list)\b")


def markdown_files(root: str) -> List[str]:
    files = [os.path.join(root, "README.md")]
    files += sorted(glob.glob(os.path.join(root, "docs", "**", "*.md"), recursive=True))
    return files


def slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path: str) -> Set[str]:
    with open(path, encoding="utf-8") as f:
        return {slug(m.group(1)) for m in re.finditer(r"^#+ (.+)$", f.read(), re.M)}


def code_pieces(text: str) -> Iterator[str]:
    """Inline code spans and the lines of fenced blocks (a line ending in \\ joined)."""
    fenced = re.compile(r"^```[^\n]*\n(.*?)^```", re.M | re.S)
    for block in fenced.finditer(text):
        yield from block.group(1).replace("\\\n", " ").splitlines()
    for span in re.finditer(r"`([^`\n]+)`", fenced.sub("", text)):
        yield span.group(1)


def expand_braces(token: str) -> List[str]:
    m = re.search(r"\{([^{}]*)\}", token)
    if not m:
        return [token]
    out: List[str] = []
    for alt in m.group(1).split(","):
        out += expand_braces(token[:m.start()] + alt + token[m.end():])
    return out


def cmake_targets(root: str) -> Set[str]:
    with open(os.path.join(root, "CMakeLists.txt"), encoding="utf-8") as f:
        text = f.read()
    names = set(re.findall(r"add_executable\((\w+)", text))
    names |= set(re.findall(r"taskff_add_tests\((\w+)", text))
    for cmake in glob.glob(os.path.join(root, "**", "*.cmake"), recursive=True):
        with open(cmake, encoding="utf-8") as f:
            names |= set(re.findall(r"add_executable\((\w+)", f.read()))
    return names | {"python"}


def help_flags(tool: str) -> Tuple[Dict[str, Set[str]], Set[str]]:
    top = subprocess.run([tool, "--help"], capture_output=True, text=True, check=True).stdout
    subs = set(re.findall(r"^  (\w+) {2,}", top.split("Subcommands:")[1], re.M))
    flags = {}
    for sub in subs:
        out = subprocess.run([tool, sub, "--help"], capture_output=True, text=True,
                             check=True).stdout
        flags[sub] = set(FLAG.findall(out)) - {"--help"}
    return flags, subs


def check_links(path: str, text: str, root: str) -> List[str]:
    errors = []
    for m in re.finditer(r"\]\(([^)\s]+)\)", text):
        target = m.group(1)
        if re.match(r"[a-z]+:", target):
            continue
        file_part, _, anchor = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part \
            else path
        if not os.path.exists(dest):
            errors.append(f"{path}: link to {target}: no such file")
        elif anchor and dest.endswith(".md") and anchor not in anchors(dest):
            errors.append(f"{path}: link to {target}: no heading '{anchor}' there")
    return errors


def check_paths(path: str, piece: str, root: str, targets: Set[str]) -> List[str]:
    errors = []
    for raw in re.split(r"[\s=(),'\"]+", piece):
        token = raw.rstrip(".:;")
        if token.startswith("./"):
            token = token[2:]
        if token.startswith("build/"):
            name = token.split("/")[1]
            if name and name not in targets:
                errors.append(f"{path}: `{token}`: no target '{name}' in CMakeLists.txt")
            continue
        if not token.startswith(PREFIXES) and token not in TOP_FILES:
            continue
        if re.search(r"[A-Z]{3,}|<|\.\.\.|…|(^|/)my_", token):  # RUN/, NAME, <x>, my_learner
            continue
        for each in expand_braces(token):
            if not glob.glob(os.path.join(root, each)) and not glob.glob(os.path.join(root, each + ".*")):
                errors.append(f"{path}: `{token}`: no such path")
    return errors


def check_flags(path: str, piece: str, flags: Dict[str, Set[str]]) -> List[str]:
    errors = []
    commands = list(SUBCOMMAND.finditer(piece))
    for i, m in enumerate(commands):
        end = commands[i + 1].start() if i + 1 < len(commands) else len(piece)
        rest = re.split(r"[|;&#]", piece[m.end():end])[0]  # up to a pipe or comment
        for flag in FLAG.findall(rest):
            if flag not in flags[m.group(1)]:
                errors.append(f"{path}: `taskff {m.group(1)} … {flag}`: not a flag of "
                              f"`taskff {m.group(1)} --help`")
    return errors


def check_synopsis(root: str, flags: Dict[str, Set[str]], subs: Set[str]) -> List[str]:
    path = os.path.join(root, "docs", "cli.md")
    with open(path, encoding="utf-8") as f:
        block = re.search(r"^```sh\n(.*?)^```", f.read(), re.M | re.S).group(1)
    listed: Dict[str, Set[str]] = {}
    for line in block.splitlines():
        m = re.match(r"taskff (\w+)", line)
        if m:
            listed.setdefault(m.group(1), set()).update(FLAG.findall(line))
    errors = []
    for sub in sorted(subs | set(listed)):
        if sub not in listed:
            errors.append(f"{path}: the synopsis lacks `taskff {sub}`")
        elif sub not in subs:
            errors.append(f"{path}: the synopsis lists `taskff {sub}`, not a subcommand")
        else:
            for flag in sorted(flags[sub] - listed[sub]):
                errors.append(f"{path}: the synopsis of `taskff {sub}` lacks {flag}")
            for flag in sorted(listed[sub] - flags[sub]):
                errors.append(f"{path}: the synopsis of `taskff {sub}` lists {flag}, "
                              "which its --help does not")
    return errors


def check_generated(root: str, tool: str) -> List[str]:
    """A block of a page between `<!-- taskff list X: begin -->` and its end marker is what
    `taskff list X` prints: the page cannot fall out of step with the program's table."""
    errors: List[str] = []
    for path in markdown_files(root):
        with open(path, encoding="utf-8") as f:
            text = f.read()
        for m in re.finditer(r"<!-- taskff list (\w+): begin -->\n(.*?)<!-- taskff list \1: end -->",
                             text, re.S):
            printed = subprocess.run([tool, "list", m.group(1)], capture_output=True, text=True,
                                     check=True).stdout
            if m.group(2) != printed:
                errors.append(f"{path}: the block of `taskff list {m.group(1)}` is not what the "
                              f"program prints (paste its output between the markers)")
    return errors


NUMBER = r"-?\d+(?:\.\d+)?"
R_QUOTE = re.compile(r"\bR(?:_\w+)?\s*(?:=|is|of|:)?\s*\**\s*(" + NUMBER + r")(?!\.?\d)")
ESTIMATE = re.compile(r"(?<![\w.])(" + NUMBER + r")\**\s*\[(" + NUMBER + r"),\s*(" + NUMBER + r")\]")


def places(number: str) -> int:
    return len(number.split(".")[1]) if "." in number else 0


def tabled(value: str, table: List[str]) -> bool:
    """Whether a number of the prose agrees with one of the table's at the coarser of their
    two precisions (18.79 quotes a table's 18.8, 4.2 its 4.21; 3.3 does not quote 3.56, and
    no decimal quotes a table's integer, which would match nearly anything)."""
    for t in table:
        if float(t) == float(value):
            return True
        shown = min(places(t), places(value))
        if places(t) == 0 and places(value) > 0:
            continue
        step = decimal.Decimal(1).scaleb(-shown)
        if (decimal.Decimal(t).quantize(step, decimal.ROUND_HALF_UP) ==
                decimal.Decimal(value).quantize(step, decimal.ROUND_HALF_UP)):
            return True
    return False


def page_parts(text: str) -> Tuple[List[str], List[List[Tuple[int, str]]]]:
    """A page's table numbers, and its prose as paragraphs of (line number, text) with code,
    comments and link targets left out."""
    table: List[str] = []
    paragraphs: List[List[Tuple[int, str]]] = [[]]
    in_code = False
    for number, line in enumerate(text.split("\n"), 1):
        if line.startswith("```"):
            in_code = not in_code
        elif not in_code and line.lstrip().startswith("|"):
            table += re.findall(NUMBER, line)
        elif not in_code and line.strip():
            paragraphs[-1].append((number, re.sub(r"<!--.*?-->|`[^`]*`", "", line)))
        elif paragraphs[-1]:
            paragraphs.append([])
    return table, paragraphs


def check_quotes(path: str, text: str, tables: Dict[str, List[str]]) -> List[str]:
    """A results page's prose quotes only tables: the R values and the estimates with
    intervals of its prose are numbers of its own tables or of a results page the same
    paragraph links to (`tables`: each results page's table numbers, by file name)."""
    table, paragraphs = page_parts(text)
    errors = []
    for paragraph in paragraphs:
        linked = [os.path.basename(n) for _, line in paragraph
                  for n in re.findall(r"\]\(([\w./]+\.md)", line)]
        allowed = table + [v for n in linked for v in tables.get(n, [])]
        for number, line in paragraph:
            line = re.sub(r"\]\([^)]*\)", "]", line)
            quoted = [m.group(1) for m in R_QUOTE.finditer(line)]
            quoted += [v for m in ESTIMATE.finditer(line) for v in m.groups()]
            errors += [f"{path}:{number}: {v} is quoted in the prose but is not in a table of "
                       f"the page or of a results page the paragraph links to (at that "
                       f"precision): table it, or quote the table" for v in quoted
                       if not tabled(v, allowed)]
    return errors


def check_results_pages(root: str) -> List[str]:
    """check_quotes on every results page, after proving on a page that contradicts itself
    that it would say so."""
    contradiction = "| learner | R |\n|---|---|\n| probed | 4.28 [2.05, 6.45] |\n\nprobed: R = 4.2.\n"
    assert len(check_quotes("self-test", contradiction, {})) == 1, "check_quotes missed 4.2 ≠ 4.28"
    assert not check_quotes("self-test", contradiction.replace("4.2.", "4.28 [2.05, 6.45]."), {}),\
        "check_quotes refused a number of the table"
    linking = "See [runs](runs.md): R = 4.2.\n"
    assert check_quotes("self-test", linking, {}) and \
        not check_quotes("self-test", linking, {"runs.md": ["4.21"]}), "a linked page's table"
    pages = {os.path.basename(p): p for p in glob.glob(os.path.join(root, "docs", "results", "*.md"))}
    texts = {}
    for name, path in pages.items():
        with open(path, encoding="utf-8") as f:
            texts[name] = f.read()
    tables = {name: page_parts(text)[0] for name, text in texts.items()}
    errors: List[str] = []
    for name in sorted(pages):
        errors += check_quotes(pages[name], texts[name], tables)
    # The README quotes the main job: its prose as a results page's, its table from the page.
    readme = os.path.join(root, "README.md")
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    errors += check_quotes(readme, text, tables)
    errors += [f"{readme}: {v} of its table is not in docs/results/main_job.md's tables"
               for v in page_parts(text)[0] if "." in v and not tabled(v, tables["main_job.md"])]
    return errors


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tool", required=True, help="the taskff program")
    ap.add_argument("--root", required=True, help="the source tree")
    args = ap.parse_args()
    flags, subs = help_flags(args.tool)
    targets = cmake_targets(args.root)
    errors = check_synopsis(args.root, flags, subs)
    errors += check_generated(args.root, args.tool)
    errors += check_results_pages(args.root)
    files = markdown_files(args.root)
    for path in files:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        errors += check_links(path, text, args.root)
        for piece in code_pieces(text):
            errors += check_paths(path, piece, args.root, targets)
            errors += check_flags(path, piece, flags)
    for e in errors:
        print(e)
    print(f"docs_test: {len(files)} pages, {len(errors)} problems")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
