#!/usr/bin/env python3
"""Fails when the repository points at something it does not contain.

    tests/tools/check_doc_links.py SOURCE_DIR

Checks, over the repository's files (git ls-files inside a git work tree,
else every file below SOURCE_DIR outside build folders):

1. every relative link of a Markdown file, [text](target) or a reference
   definition [label]: target, names a file or folder that exists (the
   #anchor is not checked; links with a scheme such as https: are skipped);
2. every mention of docs/NAME.md in any text file names an existing doc;
3. no text file cites the notes that hbf was built from but does not ship
   (their file names are listed in FORBIDDEN below), a path of the machine
   hbf was developed on, or the helper scripts of those notes. Facts are
   cited from docs/ or from their primary source (docs/sources.md);
4. the README's index (its "## Documentation" section) links every
   Markdown file of docs/ and the benchmark record, so that a newcomer
   finds each from the README.

Prints one line per problem (file:line: what) and exits 1 if there is any,
0 otherwise.
"""

import os
import re
import subprocess
import sys

# Spelled in pieces so that this file does not match itself.
FORBIDDEN = [
    "grl" + "-facts",
    "half-cheetah" + ".md",
    "lcm" + "-ecosystem",
    "perf" + "-anchors",
    "style" + "-anchors",
    "realtime" + ".md",
    "test" + "-network.md",
    "research" + " notes",
    "research" + "/",
    "SPEC" + " §",
    "SPEC" + ".md",
    "shared" + "/research",
    "/work" + "/",
    "ddpg" + "_torch.py",
    "flops" + ".py",
    "fma" + "_peak",
]

# Lines allowed to keep an old citation: none now. Each entry would be
# (path, exact text of the offending line); a new occurrence anywhere else
# fails.
PENDING = set()

INLINE_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REF_DEF = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s.*)?$")
DOC_MENTION = re.compile(r"(?<![\w/.-])docs/[A-Za-z0-9_.-]+\.md\b")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def repository_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z"],
                             check=True, capture_output=True).stdout
        return sorted(p for p in out.decode().split("\0") if p)
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for folder, dirs, names in os.walk(root):
        dirs[:] = [d for d in dirs if not d.startswith(".") and
                   not os.path.exists(os.path.join(folder, d, "CMakeCache.txt"))]
        for name in names:
            files.append(os.path.relpath(os.path.join(folder, name), root))
    return sorted(files)


def read_text(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data:
        return None  # binary
    return data.decode("utf-8", errors="replace")


def strip_code(line, in_fence):
    """Returns (line without inline code, new fence state)."""
    if line.lstrip().startswith("```"):
        return "", not in_fence
    if in_fence:
        return "", in_fence
    return re.sub(r"`[^`]*`", "", line), in_fence


def check(root):
    problems = []
    self_path = os.path.relpath(os.path.abspath(__file__),
                                os.path.abspath(root))
    for rel in repository_files(root):
        path = os.path.join(root, rel)
        text = read_text(path)
        if text is None:
            continue
        lines = text.splitlines()
        if rel != self_path:
            for n, line in enumerate(lines, 1):
                for word in FORBIDDEN:
                    if word in line and (rel, line.strip()) not in PENDING:
                        problems.append("%s:%d: cites '%s', which is not in "
                                        "the repository" % (rel, n, word))
                for m in DOC_MENTION.finditer(line):
                    if not os.path.isfile(os.path.join(root, m.group(0))):
                        problems.append("%s:%d: %s does not exist" %
                                        (rel, n, m.group(0)))
        if not rel.endswith(".md"):
            continue
        in_fence = False
        for n, raw in enumerate(lines, 1):
            line, in_fence = strip_code(raw, in_fence)
            targets = [m.group(1) for m in INLINE_LINK.finditer(line)]
            ref = REF_DEF.match(line)
            if ref:
                targets.append(ref.group(1))
            for target in targets:
                if SCHEME.match(target) or target.startswith("#"):
                    continue
                file_part = target.split("#", 1)[0].split("?", 1)[0]
                if not file_part:
                    continue
                resolved = os.path.normpath(
                    os.path.join(os.path.dirname(path), file_part))
                if not os.path.exists(resolved):
                    problems.append("%s:%d: link to a missing file: %s" %
                                    (rel, n, target))
    problems += check_readme_index(root)
    return problems


def check_readme_index(root):
    """Rule 4: every doc is in the README's index."""
    text = read_text(os.path.join(root, "README.md")) or ""
    section = text.split("## Documentation", 1)
    if len(section) < 2:
        return ["README.md: no '## Documentation' section (the index)"]
    index = section[1].split("\n## ", 1)[0]
    linked = {os.path.normpath(m.group(1).split("#", 1)[0])
              for m in INLINE_LINK.finditer(index)}
    expected = [rel for rel in repository_files(root)
                if (rel.startswith("docs/") and rel.count("/") == 1 and
                    rel.endswith(".md")) or rel == "tests/benchmark/RESULTS.md"]
    return ["README.md: the index ('## Documentation') does not link %s" % rel
            for rel in expected if rel not in linked]


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    if not os.path.isdir(root):
        print("usage: check_doc_links.py SOURCE_DIR", file=sys.stderr)
        return 2
    problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print("%d problem(s); cite docs/ or the primary source "
              "(docs/sources.md)" % len(problems))
        return 1
    print("links and citations: no problem")
    return 0


if __name__ == "__main__":
    sys.exit(main())
