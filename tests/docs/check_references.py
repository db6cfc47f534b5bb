#!/usr/bin/env python3
"""Checks that every documentation reference in the repository resolves inside the repository.

Usage: check_references.py REPOSITORY_ROOT

Scans the sources (C++, CMake, Python, shell, Markdown, JSON, DBC and a few other text files; build
directories and .git are skipped) and reports, as FILE:LINE: message, each

  * reference to a page of docs/ (`docs/method.md`, `docs/can_interface.md 3`, `docs/background.md 8.2
    and 8.5`, `docs/can_interface.md "E2E protection"`) whose page does not exist, or whose section number
    or quoted title is not a heading of that page;
  * path that leaves the repository for the documents it used to cite (`../shared`, the paper's text
    file);
  * bare name of one of those documents (method.md, can_matrix.md, ecosystem.md, lessons.md, design.md)
    that is not a path to a file of the repository.

The few lines that must keep such a name, because they are program behaviour rather than documentation
(the contract tests compare their copy of the customer's matrix page with the original when it is
present; two messages that tests expect verbatim), are listed in ALLOWED with the reason; an entry that
no longer matches any line is reported as well, so the list cannot go stale.

Exit status 0 when everything resolves, 1 otherwise (with the count), 2 on a usage error.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path
from typing import Dict, List, Set, Tuple

SKIP_DIRS = {".git", "__pycache__"}
SUFFIXES = {".cpp", ".hpp", ".h", ".cc", ".c", ".inc", ".cmake", ".py", ".sh", ".md", ".json", ".dbc",
            ".dict", ".ld", ".txt"}
OLD_NAMES = ("method", "can_matrix", "ecosystem", "lessons", "design")

# (file relative to the root, text on the line, reason). Each must match at least one finding.
ALLOWED: List[Tuple[str, str, str]] = [
    ("tests/contract/CMakeLists.txt", "MU_SHARED=${PROJECT_SOURCE_DIR}/../shared",
     "DataCopyTest compares data/ with the customer's originals beside the project when present"),
    ("tests/contract/CMakeLists.txt", "MU_MATRIX=${MU_CONTRACT_DATA_DIR}/can_matrix.md",
     "the test data file tests/contract/data/can_matrix.md, named through a CMake variable"),
    ("tests/contract/py/test_dbc_contract.py", '_HERE / "../../../../shared"',
     "default location of the customer's originals for DataCopyTest"),
    ("tests/contract/py/test_dbc_contract.py", 'SHARED_PATH / "docs/can_matrix.md"',
     "the original of the matrix page inside the customer's documents, for DataCopyTest"),
    ("host_sim/scenario/src/scenario_parser.cpp", "is not an input frame of can_matrix.md",
     "an error message of mu_sim (program output, not a comment)"),
    ("tests/host_sim_io/scenario_parser_test.cpp", "is not an input frame of can_matrix.md",
     "the test's expected copy of that error message"),
    ("tests/contract/e2e_p1_test.cpp", "check value (can_matrix.md; CRC-8/GSM-A",
     "an assertion message string (program text, not a comment)"),
]

DOC_REF = re.compile(r"(?<![\w.-])((?:\.\./)*)docs/([\w-]+)\.md\b")
NUMBER = r"\d+(?:\.\d+)*(?!\w)"  # not the 0 of 0x300
FIRST_SECTION = re.compile(r"[ \t]*(?:§[ \t]*|sections?[ \t]+)?(" + NUMBER + r")")
MORE_SECTION = re.compile(r"(?:,[ \t]*|[ \t]+and[ \t]+|[ \t]*/[ \t]*)(?:sections?[ \t]+)?(" + NUMBER + r")")
QUOTED_TITLE = re.compile(r'[ \t]*,?[ \t]*\(?"([^"]{3,80})"')
HEADING = re.compile(r"^#{1,6}[ \t]+(.*?)[ \t]*#*[ \t]*$")
HEADING_NUMBER = re.compile(r"^(\d+(?:\.\d+)*)\.?(?:[ \t]|$)")
OUTSIDE = re.compile(r"(?:\.\./|/work/)shared\b|\bseed/paper\.txt\b|\bpaper\.txt\b")
OLD_NAME = re.compile(r"(?<![\w.-])(" + "|".join(OLD_NAMES) + r")\.md\b")
PATH_BEFORE = re.compile(r"([\w.${}@-]+/)+$")
COMMENT_LEAD = re.compile(r'^[ \t]*(?://+|#+|\*+|/\*+|"""|--)?[ \t]*')


def source_files(root: Path) -> List[Path]:
    files = []
    for directory, subdirs, names in os.walk(root):
        rel = Path(directory).relative_to(root)
        subdirs[:] = sorted(d for d in subdirs
                            if d not in SKIP_DIRS and not (rel == Path(".") and d.startswith("build")))
        for name in sorted(names):
            path = Path(directory) / name
            if path.suffix in SUFFIXES or name == "CMakeLists.txt":
                files.append(path)
    return files


def headings(page: Path) -> Tuple[Set[str], List[str]]:
    numbers: Set[str] = set()
    titles: List[str] = []
    in_code = False
    for line in page.read_text(encoding="utf-8", errors="replace").splitlines():
        if line.lstrip().startswith("```"):
            in_code = not in_code
            continue
        match = None if in_code else HEADING.match(line)
        if match:
            title = match.group(1)
            titles.append(title.lower())
            number = HEADING_NUMBER.match(title)
            if number:
                numbers.add(number.group(1))
    return numbers, titles


class Checker:
    def __init__(self, root: Path):
        self.root = root
        self.errors: List[str] = []
        self.pages: Dict[str, Tuple[Set[str], List[str]]] = {}
        self.allowed_used = [False] * len(ALLOWED)
        self.references = 0

    def error(self, path: Path, line_number: int, message: str) -> None:
        self.errors.append(f"{path.relative_to(self.root)}:{line_number}: {message}")

    def allowed(self, path: Path, line: str) -> bool:
        rel = path.relative_to(self.root).as_posix()
        for index, (file_name, text, _reason) in enumerate(ALLOWED):
            if rel == file_name and text in line:
                self.allowed_used[index] = True
                return True
        return False

    def page(self, name: str):
        if name not in self.pages:
            page = self.root / "docs" / (name + ".md")
            self.pages[name] = headings(page) if page.is_file() else None
        return self.pages[name]

    def check_doc_reference(self, path: Path, number: int, line: str, following: str, match) -> None:
        self.references += 1
        if match.group(1):
            self.error(path, number, f"docs/{match.group(2)}.md: write the path from the repository root, "
                                     "without ../")
            return
        name = match.group(2)
        page = self.page(name)
        if page is None:
            self.error(path, number, f"docs/{name}.md does not exist")
            return
        numbers, titles = page
        rest = line[match.end():]
        if rest.strip() == "":  # the section may follow on the next comment line
            rest = " " + COMMENT_LEAD.sub("", following, count=1)
        sections = []
        first = FIRST_SECTION.match(rest)
        if first:
            sections.append(first.group(1))
            position = first.end()
            while True:
                more = MORE_SECTION.match(rest, position)
                if not more:
                    break
                sections.append(more.group(1))
                position = more.end()
        else:
            quoted = QUOTED_TITLE.match(rest)
            if quoted and not any(quoted.group(1).lower() in title for title in titles):
                self.error(path, number, f'docs/{name}.md has no heading "{quoted.group(1)}"')
        for section in sections:
            if section not in numbers:
                self.error(path, number, f"docs/{name}.md has no section {section}")

    def check_old_name(self, path: Path, number: int, line: str, match) -> None:
        before = PATH_BEFORE.search(line[:match.start()])
        if before:
            prefix = before.group(0)
            file_name = match.group(1) + ".md"
            if prefix.endswith("docs/") and (self.root / "docs" / file_name).is_file():
                return  # a docs/ reference, checked by check_doc_reference
            for base in (path.parent, self.root):
                if "$" not in prefix and (base / prefix / file_name).is_file():
                    return  # a path to a file of the repository
        self.error(path, number,
                   f"{match.group(0)}: a document outside the repository; cite its page in docs/")

    def check_file(self, path: Path) -> None:
        if path.resolve() == Path(__file__).resolve():
            return
        try:
            lines = path.read_text(encoding="utf-8").splitlines()
        except UnicodeDecodeError:
            lines = path.read_text(encoding="latin-1").splitlines()
        for index, line in enumerate(lines):
            number = index + 1
            following = lines[index + 1] if index + 1 < len(lines) else ""
            findings = []
            for match in OUTSIDE.finditer(line):
                findings.append(("outside", match))
            for match in DOC_REF.finditer(line):
                findings.append(("doc", match))
            for match in OLD_NAME.finditer(line):
                findings.append(("old", match))
            if not findings:
                continue
            if self.allowed(path, line):
                continue
            for kind, match in findings:
                if kind == "outside":
                    self.error(path, number, f"{match.group(0)}: a path outside the repository")
                elif kind == "doc":
                    self.check_doc_reference(path, number, line, following, match)
                else:
                    self.check_old_name(path, number, line, match)

    def run(self) -> int:
        for path in source_files(self.root):
            self.check_file(path)
        for used, (file_name, text, reason) in zip(self.allowed_used, ALLOWED):
            if not used:
                self.errors.append(f"{Path(__file__).name}: allowlist entry no longer matches: "
                                   f"{file_name}: {text!r} ({reason})")
        for message in self.errors:
            print(message)
        if self.errors:
            print(f"{len(self.errors)} unresolved documentation reference(s)")
            return 1
        print(f"{self.references} documentation references resolve")
        return 0


def main(argv: List[str]) -> int:
    if len(argv) != 2 or not Path(argv[1]).is_dir():
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    return Checker(Path(argv[1]).resolve()).run()


if __name__ == "__main__":
    sys.exit(main(sys.argv))
