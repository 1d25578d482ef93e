#!/usr/bin/python3
"""The documentation cannot go stale: its links resolve and its command blocks run.

  docs_test.py links  --source SRC
      every relative link and image of README.md, docs/**/*.md and mjcf/README.md names a
      file of the source tree (and, with #anchor, a heading of that page); the README's
      first code block is the two set-up commands, and .ci/run runs its test command.
  docs_test.py blocks --source SRC --build BUILD --tmp TMP [PAGE...]
      every ```sh block of README.md and docs/guides/*.md (or of the PAGEs) runs, in
      order, under bash -e -o pipefail, from the top folder of a copy of the source tree
      in TMP with build/ linked to BUILD; outputs stay in the copy.

The marker convention (docs/README.md, "Command blocks are tested"): HTML comments
between the previous code block and a ```sh block steer the test for that block:

  <!-- doc-test: skip: REASON -->        not run (the set-up itself, hardware, a cluster)
  <!-- doc-test: duration S -->          every experiment of the copy lasts S seconds
                                         (duration_s: S in config/**/*.yaml)
  <!-- doc-test: replace "OLD" "NEW" --> OLD replaced by NEW in the block's text before it
                                         runs (fewer evaluations, a free port); repeatable

The blocks of one page share the copy (a later block may read an earlier one's outputs);
config/ is restored before each block. The environment gives DOC_TEST_PORT, a free TCP
port on the loopback, BUILD/bin first on PATH and PNEUMARM_DATA_DIR naming the copy.
"""

import argparse
import os
import re
import resource
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# pages linked before they exist: written on another branch, merged with this one
PENDING_PAGES = set()

SETUP_BLOCK = [
    "scripts/setup && build/bin/pneumarm reproduce --out out/reproduce",
    "scripts/setup && ctest --test-dir build --output-on-failure -j2",
]
BLOCK_TIMEOUT_S = 240  # one block, on a busy machine; the durations keep it to seconds
SHELL_INFO = {"sh", "bash", "shell"}
MARKER = re.compile(r"^\s*<!--\s*doc-test:\s*(.*?)\s*-->\s*$")


class DocError(Exception):
    pass


class Block:
    def __init__(self, page, line, info, text, directives):
        self.page = page          # path relative to the source tree
        self.line = line          # 1-based line of the opening fence
        self.info = info          # the fence's info string ("sh", "yaml", "")
        self.text = text
        self.skip = None          # the reason, when skipped
        self.duration_s = None
        self.replacements = []
        for where, directive in directives:
            self._apply(where, directive)
        if (directives and self.info not in SHELL_INFO):
            raise DocError(f"{page}:{directives[0][0]}: a doc-test marker before a block that "
                           f"is not ```sh (```{self.info})")

    def _apply(self, where, directive):
        name, _, rest = directive.partition(" ")
        name = name.rstrip(":")
        rest = rest.strip()
        if name == "skip":
            if not rest:
                raise DocError(f"{self.page}:{where}: doc-test: skip needs a reason")
            self.skip = rest
        elif name == "duration":
            try:
                value = float(rest)
            except ValueError:
                value = float("nan")
            if not value > 0:
                raise DocError(f"{self.page}:{where}: doc-test: duration takes seconds > 0, "
                               f"got '{rest}'")
            self.duration_s = rest
        elif name == "replace":
            try:
                parts = shlex.split(rest)
            except ValueError as e:
                raise DocError(f"{self.page}:{where}: doc-test: replace: {e}")
            if len(parts) != 2:
                raise DocError(f"{self.page}:{where}: doc-test: replace takes \"OLD\" \"NEW\"")
            self.replacements.append((where, parts[0], parts[1]))
        else:
            raise DocError(f"{self.page}:{where}: unknown doc-test marker '{name}' "
                           "(skip, duration, replace)")

    def command_text(self):
        text = self.text
        for where, old, new in self.replacements:
            if old not in text:
                raise DocError(f"{self.page}:{where}: doc-test: replace: '{old}' is not in the "
                               f"block of line {self.line}")
            text = text.replace(old, new)
        return text


def read_blocks(source, page):
    """The fenced code blocks of a page, with the doc-test markers before each."""
    lines = (source / page).read_text(encoding="utf-8").split("\n")
    blocks, directives = [], []
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if m:
            directives.append((i + 1, m.group(1)))
            i += 1
            continue
        fence = re.match(r"^(\s*)(```+|~~~+)\s*([\w+-]*)", lines[i])
        if not fence:
            i += 1
            continue
        indent, marks, info = fence.group(1), fence.group(2), fence.group(3)
        start = i
        body = []
        i += 1
        while i < len(lines) and not lines[i].strip().startswith(marks):
            body.append(lines[i][len(indent):] if lines[i].startswith(indent) else lines[i])
            i += 1
        if i == len(lines):
            raise DocError(f"{page}:{start + 1}: a code block that is never closed")
        blocks.append(Block(page, start + 1, info, "\n".join(body) + "\n", directives))
        directives = []
        i += 1
    if directives:
        raise DocError(f"{page}:{directives[0][0]}: a doc-test marker after the last code block")
    return blocks


def github_anchor(heading, seen):
    slug = heading.strip().lower()
    slug = re.sub(r"[^\w\- ]", "", slug)
    slug = slug.replace(" ", "-")
    n = seen.get(slug, 0)
    seen[slug] = n + 1
    return slug if n == 0 else f"{slug}-{n}"


def anchors_of(path):
    seen, anchors = {}, set()
    in_code = False
    for line in path.read_text(encoding="utf-8").split("\n"):
        if re.match(r"^\s*(```|~~~)", line):
            in_code = not in_code
            continue
        m = None if in_code else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            anchors.add(github_anchor(m.group(1), seen))
    return anchors


def prose_of(text):
    """The page without code blocks and inline code, where links are links."""
    text = re.sub(r"(?ms)^\s*(```+|~~~+).*?^\s*\1\s*$", "", text)
    return re.sub(r"`[^`\n]*`", "", text)


LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def check_links(source):
    pages = [Path("README.md"), Path("mjcf/README.md")]
    pages += sorted(p.relative_to(source) for p in (source / "docs").rglob("*.md"))
    problems, checked, pending = [], 0, set()
    for page in pages:
        text = (source / page).read_text(encoding="utf-8")
        for target in LINK.findall(prose_of(text)):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target):
                continue  # a URL: not checked offline
            checked += 1
            path_part, _, anchor = target.partition("#")
            resolved = (source / page.parent / path_part) if path_part else source / page
            rel = os.path.relpath(resolved, source)
            if rel.startswith(".."):
                problems.append(f"{page}: link '{target}' leaves the source tree")
                continue
            if not resolved.exists():
                if rel in PENDING_PAGES:
                    pending.add(rel)
                    continue
                problems.append(f"{page}: link '{target}': no {rel}")
                continue
            if anchor and resolved.suffix == ".md" and anchor not in anchors_of(resolved):
                problems.append(f"{page}: link '{target}': no heading #{anchor} in {rel}")
    for rel in sorted(pending):
        print(f"note: {rel} is linked but not written yet (pending on another branch)")
    print(f"{checked} links in {len(pages)} pages")
    return problems


def check_setup_block(source):
    blocks = read_blocks(source, Path("README.md"))
    problems = []
    if not blocks or blocks[0].text.strip().split("\n") != SETUP_BLOCK:
        problems.append("README.md: the first code block is not the two set-up commands:\n  " +
                        "\n  ".join(SETUP_BLOCK))
    elif blocks[0].skip is None:
        problems.append("README.md: the set-up block needs a doc-test skip marker")
    ci = (source / ".ci" / "run").read_text(encoding="utf-8").split("\n")
    if SETUP_BLOCK[1] not in [line.strip() for line in ci]:
        problems.append(f".ci/run does not run the README's test command '{SETUP_BLOCK[1]}'")
    return problems


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def restore_config(source, copy, duration_s):
    shutil.rmtree(copy / "config", ignore_errors=True)
    shutil.copytree(source / "config", copy / "config")
    if duration_s is None:
        return
    for yaml in (copy / "config").rglob("*.yaml"):
        text = yaml.read_text(encoding="utf-8")
        shorter = re.sub(r"(?m)^duration_s:\s*[^\s#]+", f"duration_s: {duration_s}", text)
        if shorter != text:
            yaml.write_text(shorter, encoding="utf-8")


def make_copy(source, build, tmp, page):
    copy = Path(tempfile.mkdtemp(prefix="docs_" + re.sub(r"\W", "_", str(page)) + "_", dir=tmp))
    # the source tree as it is (3 MB), without build trees, outputs and git's files
    for entry in source.iterdir():
        if entry.name.startswith(("build", ".git", "out", "cmake-build")):
            continue
        if entry.is_dir():
            shutil.copytree(entry, copy / entry.name, symlinks=True)
        else:
            shutil.copy2(entry, copy / entry.name)
    (copy / "build").symlink_to(build.resolve())
    (copy / "tmp").mkdir()
    return copy


def child_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_block(block, source, copy, build):
    restore_config(source, copy, block.duration_s)
    env = dict(os.environ)
    env["PATH"] = str(build.resolve() / "bin") + os.pathsep + env.get("PATH", "")
    env["PNEUMARM_DATA_DIR"] = str(copy)
    env["DOC_TEST_PORT"] = str(free_port())
    env["TMPDIR"] = str(copy / "tmp")
    started = time.monotonic()
    cpu_before = child_cpu_s()
    # output to a file, not a pipe: a background process the block left behind must not
    # hold the test until it ends
    log = copy / "tmp" / f"block_{block.line}.out"
    with open(log, "wb") as out:
        process = subprocess.Popen(["bash", "-e", "-o", "pipefail", "-c", block.command_text()],
                                   cwd=copy, env=env, stdout=out, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL, start_new_session=True)
        try:
            code = process.wait(timeout=BLOCK_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            code = f"timeout after {BLOCK_TIMEOUT_S} s"
        finally:
            # what the block left running in the background (an emulator) ends with it
            try:
                os.killpg(process.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            process.wait()
    output = log.read_bytes()
    return (code, output.decode("utf-8", "replace"), time.monotonic() - started,
            child_cpu_s() - cpu_before)


def run_blocks(source, build, tmp, pages):
    failures, ran, skipped, cpu_total = [], 0, 0, 0.0
    total_started = time.monotonic()
    for page in pages:
        blocks = [b for b in read_blocks(source, page) if b.info in SHELL_INFO]
        if not blocks:
            continue
        copy = make_copy(source, build, tmp, page)
        for block in blocks:
            where = f"{block.page}:{block.line}"
            if block.skip is not None:
                print(f"skip {where}: {block.skip}")
                skipped += 1
                continue
            code, output, seconds, cpu_s = run_block(block, source, copy, build)
            ran += 1
            cpu_total += cpu_s
            if code == 0:
                print(f"ok   {where} ({seconds:.1f} s, {cpu_s:.1f} s CPU)")
            else:
                print(f"FAIL {where} ({seconds:.1f} s, {cpu_s:.1f} s CPU): exit {code}")
                tail = "\n".join(output.rstrip().split("\n")[-30:])
                failures.append(f"{where}: exit {code}\n--- block as run\n"
                                f"{block.command_text()}--- output (last 30 lines)\n{tail}")
        shutil.rmtree(copy, ignore_errors=True)
    print(f"{ran} blocks ran, {skipped} skipped, {time.monotonic() - total_started:.1f} s, "
          f"{cpu_total:.1f} s CPU")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("check", choices=["links", "blocks"])
    parser.add_argument("--source", type=Path, required=True)
    parser.add_argument("--build", type=Path)
    parser.add_argument("--tmp", type=Path)
    parser.add_argument("pages", nargs="*", type=Path,
                        help="pages relative to the source (default: README.md, docs/guides/*.md)")
    args = parser.parse_intermixed_args()
    source = args.source.resolve()
    try:
        if args.check == "links":
            problems = check_setup_block(source) + check_links(source)
            # every page's markers parse (a typo in a marker fails here too)
            for page in [Path("README.md")] + sorted(
                    p.relative_to(source) for p in (source / "docs" / "guides").glob("*.md")):
                read_blocks(source, page)
        else:
            if args.build is None or args.tmp is None:
                parser.error("blocks needs --build and --tmp")
            if not (args.build / "bin" / "pneumarm").exists():
                raise DocError(f"{args.build}/bin/pneumarm is not built")
            args.tmp.mkdir(parents=True, exist_ok=True)
            pages = args.pages or [Path("README.md")] + sorted(
                p.relative_to(source) for p in (source / "docs" / "guides").glob("*.md"))
            problems = run_blocks(source, args.build, args.tmp, pages)
    except DocError as e:
        problems = [str(e)]
    for problem in problems:
        print(f"\nerror: {problem}", file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
