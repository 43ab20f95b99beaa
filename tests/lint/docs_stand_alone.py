#!/usr/bin/env python3
"""The docs stand alone: no Markdown file of the repository links to a file outside it or to one
that does not exist, and no doc, header, source or script cites the design notes that lived
outside the repository (DESIGN.md, ../shared). Prints each breach; exits 1 if there is one.
Usage: docs_stand_alone.py REPO_ROOT"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1]).resolve()
skip_dirs = {".git", "build", "out", "fuzz"}  # fuzz/corpus holds copies of inputs, not docs
text_suffixes = {".md", ".hpp", ".cpp", ".h", ".sh", ".py", ".txt", ".cmake", ".json", ".yaml"}
outside = re.compile(r"\.\./shared|DESIGN\.md|DESIGN §")
link = re.compile(r"\]\(([^)\s]+)\)")
breaches = []


def files():
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root)
        if rel.parts and rel.parts[0] in skip_dirs:
            continue
        if path.is_file() and path.suffix in text_suffixes:
            yield path, rel


checked_links = 0
for path, rel in files():
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        continue
    for number, line in enumerate(text.splitlines(), 1):
        if outside.search(line) and rel != pathlib.Path("tests/lint/docs_stand_alone.py"):
            breaches.append(f"{rel}:{number}: cites a file outside the repository: {line.strip()}")
        if path.suffix != ".md":
            continue
        for target in link.findall(line):
            if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                continue  # a URL or an anchor in the same file
            file_part = target.split("#", 1)[0]
            resolved = (path.parent / file_part).resolve()
            checked_links += 1
            if root not in resolved.parents and resolved != root:
                breaches.append(f"{rel}:{number}: links outside the repository: {target}")
            elif not resolved.exists():
                breaches.append(f"{rel}:{number}: links to a missing file: {target}")

for b in breaches:
    print(b, file=sys.stderr)
if breaches:
    sys.exit(1)
print(f"docs stand alone: {checked_links} relative links resolve inside the repository")
