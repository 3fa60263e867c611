#!/usr/bin/env python3
"""Assemble the walk-through into one book and render it with pandoc.

    make_book.py --root SOURCE_DIR --out BUILD_DIR/book --pandoc PANDOC

(the CMake target `book` runs it; paper/book/README.md says what the book is).
The order is paper/README.md's: its preamble, `the_paper.md` up to §1 and
`introduction.md`; then one chapter per row group of the Track 1 table
(consecutive rows that name the same section of the paper make one
chapter), each with the paper's text for the sections it names (from
`the_paper.md`), the opening Markdown comment (`/** ... */`) of every
source the row points to, the tutorial chapters (`paper/chapters/*.md`,
their code excerpts refreshed from the `// book:` markers by
`excerpts.sh`) and the opening comments of the verification programs that
prove it; then Track 2, one chapter per row; then the register, the errata,
the references, the last committed reproduction report and how the book
is made (paper/book/README.md) as appendices.

Cross-references become links inside the book: a Markdown link, a code
span or a bare file name naming a file that is in the book, `Eq. (N)` (to the numbered display
of the paper's text, id `eq-N`; `eq-s2a` for "(§2a)"), `E-NN` (to the
erratum) and `[Key]` (to the reference). A link to a repository file that
is not in the book is shown as its path, unlinked: the book lives in the
build tree and does not know where the sources are. Images are copied next
to the HTML. Everything is written under --out; nothing in the source tree
is touched.
"""
from __future__ import annotations

import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

READER = "commonmark_x-smart-subscript-superscript-emoji-raw_tex-definition_lists"
MARKER = ".isph-book"  # marks --out as ours, so that a rebuild may clear it
IMAGE_EXTENSIONS = (".png", ".svg", ".jpg", ".jpeg", ".gif")
SOURCE_EXTENSIONS = (".hpp", ".cpp", ".h")


def slug(path: str) -> str:
    return "f-" + re.sub(r"[^A-Za-z0-9]+", "-", path).strip("-").lower()


def eq_id(label: str) -> str:
    """'12' -> 'eq-12'; '§3.5a' -> 'eq-s3-5a' (the register's labels)."""
    return "eq-" + label.replace("§", "s").replace(".", "-")


def warn(message: str) -> None:
    print(f"make_book.py: warning: {message}", file=sys.stderr)


class Fences:
    """Tracks fenced and indented code blocks and display math line by line."""

    def __init__(self) -> None:
        self.fence = ""
        self.indented = False
        self.prev_blank = True
        self.math = False

    def is_code(self, line: str) -> bool:
        """True if `line` is code (or display math), to be left as it is."""
        stripped = line.strip()
        if self.fence:
            if stripped.startswith(self.fence[0] * 3) and set(stripped) <= {self.fence[0]} \
                    and len(stripped) >= len(self.fence):
                self.fence = ""
            self.prev_blank = False
            return True
        m = re.match(r"^ {0,3}(`{3,}|~{3,})", line)
        if m:
            self.fence = m.group(1)
            self.prev_blank = False
            return True
        blank = stripped == ""
        if (line.startswith("    ") or line.startswith("\t")) and (self.prev_blank or self.indented):
            self.indented = True
            self.prev_blank = False
            return True
        if not blank:
            self.indented = False
        self.prev_blank = blank
        if self.math or (line.count("$$") % 2 == 1):
            # a display that spans lines: from its opening line to its closing one
            if line.count("$$") % 2 == 1:
                self.math = not self.math
            return True
        return False


def shift_headings(text: str, level: int, first_prefix: str = "") -> str:
    """Shift the ATX headings of `text` so that its top one is at `level`."""
    lines = text.split("\n")
    fences = Fences()
    headings = []
    for k, line in enumerate(lines):
        if fences.is_code(line):
            continue
        m = re.match(r"^(#{1,6})\s+\S", line)
        if m:
            headings.append((k, len(m.group(1))))
    if not headings:
        return text
    delta = level - min(h for _, h in headings)
    for n, (k, h) in enumerate(headings):
        body = lines[k][h:].strip()
        if n == 0 and first_prefix:
            body = first_prefix + body
        lines[k] = "#" * max(1, min(6, h + delta)) + " " + body
    return "\n".join(lines)


def source_comment(path: Path) -> str | None:
    """The leading /** ... */ block of a C++ file, or None."""
    try:
        lines = path.read_text(encoding="utf-8").split("\n")
    except (OSError, UnicodeDecodeError):
        return None
    if not lines or lines[0].strip() != "/**":
        return None
    for k in range(1, len(lines)):
        if lines[k].strip() == "*/":
            return "\n".join(lines[1:k]).strip("\n")
    return None


def split_sections(text: str, levels: tuple[int, ...]) -> list[tuple[str, str]]:
    """Split Markdown at headings of the given levels: [(heading line, text)].
    The text before the first heading comes first, with an empty heading."""
    out: list[tuple[str, list[str]]] = [("", [])]
    fences = Fences()
    for line in text.split("\n"):
        if not fences.is_code(line):
            m = re.match(r"^(#{1,6})\s+\S", line)
            if m and len(m.group(1)) in levels:
                out.append((line, [line]))
                continue
        out[-1][1].append(line)
    return [(h, "\n".join(body).strip("\n")) for h, body in out]


def table_rows(text: str) -> list[list[str]]:
    """The body rows of the first pipe table in `text`, as lists of cells."""
    rows = []
    seen = False
    for line in text.split("\n"):
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not seen:
                seen = True  # the header
                continue
            if all(re.fullmatch(r":?-+:?", c) for c in cells):
                continue
            rows.append(cells)
        elif seen:
            break
    return rows


def section_numbers(label: str) -> list[str]:
    """'§3.2–§3.3' -> ['3.2', '3.3']; '§4.1, §4.2' -> ['4.1', '4.2']; '—' -> []."""
    numbers: list[str] = []
    for m in re.finditer(r"§(\d+(?:\.\d+)?)(?:\s*[–-]\s*§(\d+(?:\.\d+)?))?", label):
        a, b = m.group(1), m.group(2)
        if not b:
            numbers.append(a)
            continue
        pa, pb = a.split("."), b.split(".")
        if len(pa) == len(pb) == 2 and pa[0] == pb[0]:
            numbers += [f"{pa[0]}.{k}" for k in range(int(pa[1]), int(pb[1]) + 1)]
        elif len(pa) == len(pb) == 1:
            numbers += [str(k) for k in range(int(a), int(b) + 1)]
        else:
            numbers += [a, b]
    return numbers


def short_title(cell: str) -> str:
    """A row's description up to its first colon outside brackets and code."""
    depth, code = 0, False
    for k, ch in enumerate(cell):
        if ch == "`":
            code = not code
        elif not code and ch in "([":
            depth += 1
        elif not code and ch in ")]":
            depth -= 1
        elif not code and depth == 0 and ch == ":":
            return cell[:k].strip()
    return cell.strip()


def words(text: str) -> list[str]:
    return re.findall(r"[a-z0-9]+", re.sub(r"^#+\s*", "", text).lower())


def best_row(heading: str, titles: list[str]) -> int | None:
    """The row a Track 2 section of the walk-through is about: the one whose
    title it equals, else the one it shares the longest opening with, if
    that opening is three words or all of the shorter of the two."""
    h = words(heading)
    best, score = None, 0
    for k, title in enumerate(titles):
        t = words(title)
        if t == h or t == words(short_title(re.sub(r"^#+\s*", "", heading))):
            return k
        n = 0
        while n < min(len(h), len(t)) and h[n] == t[n]:
            n += 1
        if (n >= 3 or n == min(len(h), len(t))) and n > score:
            best, score = k, n
    return best


def brief_id(heading: str) -> str:
    return "brief-" + "-".join(words(heading))


def capitalise(text: str) -> str:
    return text[:1].upper() + text[1:] if text and text[0].islower() else text


class Book:
    def __init__(self, root: Path, out: Path, pandoc: str) -> None:
        self.root = root
        self.out = out
        self.pandoc = pandoc
        self.ids: dict[str, str] = {}  # repository path -> id of the block that holds it
        self.placed: set[str] = set()  # paths whose text is in the book
        self.blocks: list[tuple] = []  # ("raw", markdown) | ("piece", id, cls, base, text, options)
        self.eq_labels: set[str] = set()
        self.errata: set[str] = set()
        self.references: set[str] = set()
        self.images: list[str] = []
        self.missing: list[str] = []

    # ---- reading -----------------------------------------------------------
    def read(self, rel: str) -> str:
        return (self.root / rel).read_text(encoding="utf-8")

    def exists(self, rel: str) -> bool:
        return (self.root / rel).exists()

    def resolve_cell(self, cell: str) -> list[str]:
        """The repository paths a table cell names in code spans or links,
        with the walk-through's shorthands: `.cpp` after `a/b.hpp` is a/b.cpp,
        a bare name after `dir/` is in dir, a directory stands for its
        README.md, globs are expanded; arguments after a path are dropped."""
        found: list[str] = []
        last_file, base_dir = "", ""
        for code, link in re.findall(r"`([^`]+)`|\]\(([^)#\s]+)", cell):
            words = (code or link).split()
            if not words:
                continue
            token, relative = words[0], False
            if link:
                token = os.path.normpath(os.path.join("paper", token))
            elif token.startswith(".") and "/" not in token and last_file:
                token, relative = os.path.splitext(last_file)[0] + token, True
            elif "/" not in token.rstrip("/") and base_dir:
                token, relative = f"{base_dir}/{token}", True
            elif not self.exists(token.rstrip("*")) and self.exists(os.path.join("paper", token)):
                token = os.path.normpath(os.path.join("paper", token))  # the walk-through's own folder
            candidates = sorted(glob.glob(str(self.root / token))) if any(c in token for c in "*?[") \
                else [str(self.root / token)]
            for cand in candidates:
                rel = os.path.relpath(cand, self.root)
                if os.path.isdir(cand):
                    if not relative:
                        base_dir = rel
                    if os.path.isfile(os.path.join(cand, "README.md")):
                        found.append(f"{rel}/README.md")
                elif os.path.isfile(cand):
                    found.append(rel)
                    last_file = rel
        return found

    # ---- planning ----------------------------------------------------------
    def add_raw(self, markdown: str) -> None:
        self.blocks.append(("raw", markdown))

    def add_piece(self, path: str | None, cls: str, base: str, text: str, *,
                  level: int, prefix: str = "", note: str = "", eq_links: bool = True,
                  piece_id: str | None = None, equations: bool = False) -> str:
        pid = piece_id or slug(path or base)
        if path:
            self.ids.setdefault(path, pid)
            self.placed.add(path)
        self.blocks.append(("piece", pid, cls, base, text,
                            dict(level=level, prefix=prefix, note=note, eq_links=eq_links,
                                 equations=equations)))
        return pid

    def add_file(self, path: str, level: int) -> bool:
        """Place the text a row points to: a tutorial chapter, a README, or a
        source's opening comment. False if the file has nothing to place."""
        if path in self.placed:
            return False
        if path.endswith(".md"):
            if not (path.startswith("paper/chapters/") or path.endswith("/README.md")):
                return False  # the register, the errata, the report: appendices
            text = self.read(path)
            prefix = ""
            if path.startswith("paper/chapters/"):
                text = self.refresh_excerpts(path, text)
                text = re.sub(r"^# Chapter: (.)", lambda m: "# " + m.group(1).upper(), text, count=1)
                prefix = "Tutorial: "
            self.add_piece(path, "chapter", path, text, level=level, prefix=prefix)
            return True
        if path.endswith(SOURCE_EXTENSIONS):
            comment = source_comment(self.root / path)
            if comment is None:
                return False
            if not re.match(r"^#{1,6}\s", comment):
                comment = f"# `{path}`\n\n" + comment
            self.add_piece(path, "source-comment", path, comment, level=level,
                           note=f"The opening comment of `{path}`.")
            return True
        return False

    def refresh_excerpts(self, path: str, text: str) -> str:
        """The chapter with its excerpts taken from the source now, by the
        project's own excerpts.sh run on a copy in the build tree."""
        script = self.root / "paper/chapters/excerpts.sh"
        copy = self.out / "excerpts" / Path(path).name
        copy.parent.mkdir(parents=True, exist_ok=True)
        copy.write_text(text, encoding="utf-8")
        run = subprocess.run(["sh", str(script), "--update", str(copy)],
                             capture_output=True, text=True, check=False)
        if run.returncode != 0:
            warn(f"{path}: excerpts.sh failed, the chapter is shown as committed:\n{run.stderr}")
            return text
        if run.stdout.strip():
            warn(f"{path} quotes code that has changed; the book shows the source as it is now "
                 "(ctest -R book.excerpts fails until excerpts.sh --update is run)")
        return copy.read_text(encoding="utf-8")

    def plan(self) -> None:
        readme = self.read("paper/README.md")
        parts = split_sections(readme, (2,))
        preamble = parts[0][1]
        track1 = next(t for h, t in parts if h.startswith("## Track 1"))
        track2 = next(t for h, t in parts if h.startswith("## Track 2"))
        title_line, _, preamble_body = preamble.partition("\n")
        self.title = re.sub(r"^#\s*", "", title_line).strip()

        # The paper's text, by section.
        paper = split_sections(self.read("paper/the_paper.md"), (2, 3))
        self.paper_sections: list[dict] = []
        for heading, text in paper[1:]:
            m = re.match(r"^#+\s+§(\d+(?:\.\d+)?)\s", heading)
            self.paper_sections.append(dict(number=m.group(1) if m else None, heading=heading,
                                            text=text, claimed=False))
        first_numbered = next(k for k, s in enumerate(self.paper_sections) if s["number"] == "2")
        self.ids["paper/the_paper.md"] = "f-paper-the-paper-md"
        self.placed.add("paper/the_paper.md")

        # Before the tracks.
        self.add_raw("# Before the tracks")
        self.add_piece("paper/README.md", "readme", "paper/README.md",
                       "## How to read this book\n\n" + preamble_body.strip() + "\n\n" + self.about(),
                       level=2)
        front = [s for s in self.paper_sections[:first_numbered]]
        for s in front:
            s["claimed"] = True
        self.add_piece(None, "paper", "paper/the_paper.md",
                       paper[0][1] + "\n\n" + "\n\n".join(s["text"] for s in front),
                       level=2, piece_id="f-paper-the-paper-md", equations=True)
        self.add_piece("paper/introduction.md", "chapter", "paper/introduction.md",
                       self.read("paper/introduction.md"), level=2)

        # Track 1: a chapter per run of rows that name the same section.
        t1_sections = split_sections(track1, (3,))
        t1_head, _, t1_intro = t1_sections[0][1].partition("\n")
        self.add_raw("# " + re.sub(r"^#+\s*", "", t1_head))
        self.add_piece(None, "readme", "paper/README.md", t1_intro, level=2, piece_id="track-1")
        groups: list[list[list[str]]] = []
        for row in table_rows(track1):
            if groups and row[0] == groups[-1][0][0] and row[0].startswith("§"):
                groups[-1].append(row)
            else:
                groups.append([row])
        for rows in groups:
            self.track1_chapter(rows)
        closing = [s for s in self.paper_sections if not s["claimed"]]
        for heading, text in t1_sections[1:]:
            self.add_piece(None, "readme", "paper/README.md", text, level=2,
                           piece_id="track-1-establishes")
        for s in closing:
            s["claimed"] = True
            self.paper_piece(s)

        # Track 2: a chapter per row.
        t2_sections = split_sections(track2, (3,))
        t2_head, _, t2_intro = t2_sections[0][1].partition("\n")
        self.add_raw("# " + re.sub(r"^#+\s*", "", t2_head))
        self.add_piece(None, "readme", "paper/README.md", t2_intro, level=2, piece_id="track-2")
        rows = table_rows(track2)
        brief: dict[int, list[tuple[str, str]]] = {}
        unmatched = []
        for heading, text in t2_sections[1:]:
            k = best_row(heading, [short_title(r[0]) for r in rows])
            if k is None:
                unmatched.append((heading, text))
            else:
                brief.setdefault(k, []).append((heading, text))
        for k, row in enumerate(rows):
            self.track2_chapter(row, brief.get(k, []))
        if unmatched:
            self.add_raw("## The other extensions in brief")
            for heading, text in unmatched:
                self.add_piece(None, "readme", "paper/README.md", text, level=3,
                               piece_id=brief_id(heading))

        # Appendices.
        self.add_raw("# Appendices")
        for path in ("paper/equations.md", "paper/errata.md", "paper/references.md",
                     "reproduce/REPORT.md", "paper/book/README.md"):
            if not self.exists(path):
                warn(f"{path} is missing: not in the book")
                continue
            self.add_piece(path, "appendix", path, self.read(path), level=2,
                           eq_links=path != "paper/references.md")
        unplaced = [p for p in sorted(glob.glob(str(self.root / "paper/chapters/*.md")))
                    if os.path.relpath(p, self.root) not in self.placed]
        if unplaced:
            self.add_raw("## Chapters the walk-through does not place yet")
            for p in unplaced:
                rel = os.path.relpath(p, self.root)
                warn(f"{rel} is named by no row of paper/README.md: put in the appendix")
                self.add_file(rel, 3)

    def about(self) -> str:
        return ("This book is `paper/README.md` rendered with the texts it points to "
                "(`make book`; paper/book/README.md says how): each chapter of Track 1 is one "
                "section of the paper, retold, followed by the opening comment of every "
                "source file that implements it, the tutorial chapters, and the opening "
                "comments of the programs that prove it. Track 2 has one chapter per "
                "extension. The equations are numbered as the paper numbers them; "
                "`Eq. (N)` anywhere in the book links to the display.")

    def paper_piece(self, s: dict) -> None:
        pid = "paper-s" + s["number"].replace(".", "-") if s["number"] else \
            "paper-" + re.sub(r"[^a-z0-9]+", "-", s["heading"].lower()).strip("-")
        self.add_piece(None, "paper", "paper/the_paper.md", s["text"], level=3,
                       prefix="The paper: ", piece_id=pid, equations=True)

    def claim(self, numbers: list[str]) -> list[dict]:
        """The paper's sections a chapter is the first to name (a subsection
        brings its section's opening text along)."""
        by_number = {s["number"]: s for s in self.paper_sections if s["number"]}
        claimed = []
        for n in numbers:
            chain = ([n.split(".")[0]] if "." in n else []) + [n]
            for c in chain:
                s = by_number.get(c)
                if s and not s["claimed"]:
                    s["claimed"] = True
                    claimed.append(s)
        return claimed

    def row_list(self, header: list[str], rows: list[list[str]]) -> str:
        items = []
        for row in rows:
            what = row[1] if header[0] == "§" else row[0]
            rest = [f"*{name}:* {cell}" for name, cell in zip(header[2:], row[2:])]
            if header[0] != "§":
                rest.insert(0, f"*Why:* {row[1]}")
            items.append(f"- **{capitalise(what)}.** " + " ".join(
                r if r.rstrip().endswith(".") else r + "." for r in rest))
        return "\n".join(items)

    def track1_chapter(self, rows: list[list[str]]) -> None:
        label = rows[0][0]
        named = section_numbers(label)
        sections = self.claim(named)
        titled = [s for s in sections if s["number"] in named]
        if titled:
            title = "; ".join(re.sub(r"^#+\s*", "", s["heading"]) for s in titled)
        else:
            title = (label + ": " if label.startswith(("§", "Fig")) else "") + \
                short_title(rows[0][1])
        self.add_raw("## " + capitalise(title))
        self.add_piece(None, "rows", "paper/README.md",
                       self.row_list(["§", "What", "File", "Proved by"], rows), level=3,
                       piece_id=f"row-{len(self.blocks)}")
        for s in sections:
            self.paper_piece(s)
        for row in rows:
            for path in self.resolve_cell(row[2]) + self.resolve_cell(row[1]):
                self.add_file(path, 3)
            for path in self.resolve_cell(row[3]):
                if path.endswith(SOURCE_EXTENSIONS) and not path.startswith("tests/"):
                    self.add_file(path, 3)  # a verification program's opening comment

    def track2_chapter(self, row: list[str], brief: list[tuple[str, str]]) -> None:
        named = [p for cell in row for p in self.resolve_cell(cell)]
        chapters = [p for p in named if p.startswith("paper/chapters/") and p.endswith(".md")
                    and p not in self.placed]
        if chapters:
            first = self.read(chapters[0]).split("\n", 1)[0]
            title = re.sub(r"^#\s*(Chapter:\s*)?", "", first)
        else:
            title = short_title(row[0])
        self.add_raw("## " + capitalise(title))
        self.add_piece(None, "rows", "paper/README.md",
                       self.row_list(["Extension", "Why", "File", "Proved by"], [row]), level=3,
                       piece_id=f"row-{len(self.blocks)}")
        for heading, text in brief:  # the walk-through's own section on it
            self.add_piece(None, "readme", "paper/README.md", text, level=3,
                           prefix="In brief: ", piece_id=brief_id(heading))
        if chapters:  # its own title is the chapter's; the rest of it comes first
            text = self.refresh_excerpts(chapters[0], self.read(chapters[0]))
            self.add_piece(chapters[0], "chapter", chapters[0], text.split("\n", 1)[1], level=3)
        for path in self.resolve_cell(row[2]) + self.resolve_cell(row[1]) + self.resolve_cell(row[0]):
            self.add_file(path, 3)
        for path in self.resolve_cell(row[3]):
            if path.endswith(SOURCE_EXTENSIONS) and not path.startswith("tests/"):
                self.add_file(path, 3)

    # ---- rewriting ---------------------------------------------------------
    def link_target(self, base: str, target: str, text: str, image: bool) -> str | None:
        """The book's target for a Markdown link of file `base`, None to unlink."""
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            return target
        path, _, _ = target.partition("#")
        rel = os.path.normpath(os.path.join(os.path.dirname(base), path))
        if image or rel.lower().endswith(IMAGE_EXTENSIONS):
            source = self.root / rel
            dest = self.out / "media" / rel
            if source.is_file():
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(source, dest)
                self.images.append(rel)
            else:
                self.missing.append(f"{base}: image {target}")
            return f"media/{rel}"
        if rel in self.ids:
            return "#" + self.ids[rel]
        readme = os.path.join(rel, "README.md")
        if readme in self.ids:
            return "#" + self.ids[readme]
        if self.exists(rel):
            return None
        self.missing.append(f"{base}: link {target}")
        return target  # kept as written: the check names it

    def rewrite(self, text: str, base: str, eq_links: bool) -> str:
        out = []
        fences = Fences()
        for line in text.split("\n"):
            if fences.is_code(line) or re.match(r"^#{1,6}\s", line):
                out.append(line)
                continue
            out.append(self.rewrite_line(line, base, eq_links))
        return "\n".join(out)

    def named_paths(self, base: str, name: str) -> list[str]:
        """The repository paths a file name in the text of `base` may mean:
        beside `base`, from the root, and, in a source of the library, a bare
        name in any of its rooms (src/isph/*/: its file names are unique)."""
        paths = [os.path.normpath(os.path.join(os.path.dirname(base), name)), os.path.normpath(name)]
        if "/" not in name and base.startswith("src/isph/"):
            paths += sorted(os.path.relpath(p, self.root)
                            for p in glob.glob(str(self.root / "src/isph/*" / glob.escape(name))))
        return paths

    def rewrite_line(self, line: str, base: str, eq_links: bool) -> str:
        kept: list[str] = []

        def keep(s: str) -> str:
            kept.append(s)
            return f"\x00{len(kept) - 1}\x00"

        code_spans: dict[int, str] = {}

        def code_span(m: re.Match) -> str:
            placeholder = keep(m.group(0))
            code_spans[len(kept) - 1] = m.group(2).strip()
            return placeholder

        def code_link(m: re.Match) -> str:
            k = int(m.group(1))
            if k in code_spans:
                content = code_spans[k]
                for cand in self.named_paths(base, content):
                    if cand in self.ids:
                        return keep(f"[{kept[k]}](#{self.ids[cand]})")
            return m.group(0)

        def link(m: re.Match) -> str:
            bang, label, target = m.group(1), m.group(2), m.group(3).strip()
            new = self.link_target(base, target, label, bool(bang))
            if new is None:
                shown = label if os.path.basename(target.rstrip("/")) in self.restore(label, kept) \
                    else f"{label} (`{target}`)"
                return keep(shown)
            return keep(f"{bang}[{label}]({new})")

        # code spans first (nothing inside them is rewritten), then links
        # (their labels kept as written), then a code span naming a file of
        # the book becomes a link to it
        line = re.sub(r"(`+)(.+?)\1", code_span, line)
        line = re.sub(r"(!?)\[((?:[^\[\]\x00]|\x00\d+\x00)*)\]\(([^)\s]+)\)", link, line)
        line = re.sub(r"\x00(\d+)\x00", code_link, line)
        line = re.sub(r"<!--.*?-->|<https?://[^>]+>|\$\$.+?\$\$|\$[^$\s][^$]*?\$", lambda m: keep(m.group(0)), line)
        if self.references:
            keys = "|".join(sorted(self.references, key=len, reverse=True))
            line = re.sub(r"\[(" + keys + r")((?:[,;][^\[\]]*)?)\](?!\()",
                          lambda m: keep(f"[\\[{m.group(1)}{m.group(2)}\\]](#ref-{m.group(1)})"), line)
        if eq_links:
            def eqs(m: re.Match) -> str:
                def one(n: re.Match) -> str:
                    label = n.group(1)
                    return f"[({label})](#{eq_id(label)})" if label in self.eq_labels else n.group(0)
                return keep(re.sub(r"\(([^()\s]+)\)", one, m.group(0)))

            def bare(m: re.Match) -> str:
                label = m.group(1)
                return keep(f"[{m.group(0)}](#{eq_id(label)})") if label in self.eq_labels else m.group(0)
            label = r"\((?:\d+|§[\d.]+[a-z])\)"
            line = re.sub(r"\bEqs?\.\s" + label + r"(?:(?:,\s|\sand\s|,\sand\s|/|–|-)" + label + ")*",
                          eqs, line)
            line = re.sub(r"\bEq\.\s(\d{1,2})\b(?![.\d])", bare, line)  # "Eq. 2" unbracketed
        def bare_path(m: re.Match) -> str:
            for cand in self.named_paths(base, m.group(1)):
                if cand in self.ids:
                    return keep(f"[{m.group(1)}](#{self.ids[cand]})")
            return m.group(0)
        line = re.sub(r"(?<![\w/.-])((?:[\w-]+/)*[\w-]+\.(?:hpp|cpp|md))(?![\w/])", bare_path, line)
        line = re.sub(r"\bE-(\d\d)\b",
                      lambda m: keep(f"[E-{m.group(1)}](#erratum-E-{m.group(1)})")
                      if m.group(1) in self.errata else m.group(0), line)
        return self.restore(line, kept)

    @staticmethod
    def restore(text: str, kept: list[str]) -> str:
        while "\x00" in text:
            text = re.sub(r"\x00(\d+)\x00", lambda m: kept[int(m.group(1))], text)
        return text

    def anchors(self, text: str, base: str, equations: bool) -> str:
        """Ids the rest of the book links to: equations, errata, references."""
        lines = text.split("\n")
        fences = Fences()
        for k, line in enumerate(lines):
            if equations:
                m = re.match(r"^\$\$.*\\qquad\s*(?:\\text\{)?\(([^()]+)\)\}?\s*\$\$\s*$", line)
                if m and m.group(1) in self.eq_labels:
                    lines[k] = f"\n::: {{#{eq_id(m.group(1))} .equation}}\n{line}\n:::\n"
                    continue
            if fences.is_code(line):
                continue
            if base == "paper/errata.md":
                m = re.match(r"^(#{1,6})\s+E-(\d\d)\b(.*)$", line)
                if m:
                    lines[k] = f"{line} {{#erratum-E-{m.group(2)}}}"
            if base == "paper/references.md":
                m = re.match(r"^\*\*\[([A-Za-z0-9]+)\]\*\*(.*)$", line)
                if m:
                    lines[k] = f"[]{{#ref-{m.group(1)}}}**\\[{m.group(1)}\\]**{m.group(2)}"
            if base == "paper/equations.md":
                m = re.match(r"^\| \(([^()]+)\) \|(.*)$", line)
                if m and m.group(1) in self.eq_labels:
                    lines[k] = f"| [({m.group(1)})](#{eq_id(m.group(1))}) |{m.group(2)}"
        return "\n".join(lines)

    def excerpt_captions(self, text: str) -> str:
        text = re.sub(r"^<!-- excerpt (\S+) (\S+) -->$",
                      lambda m: f"*From `{m.group(1)}`, between its `// book: {m.group(2)}` markers:*\n",
                      text, flags=re.M)
        return re.sub(r"^<!-- end excerpt -->$", "", text, flags=re.M)

    def collect_targets(self) -> None:
        register = self.read("paper/equations.md")
        self.eq_labels = set(re.findall(r"^\| \(([^()]+)\) \|", register, flags=re.M))
        self.errata = set(re.findall(r"^#{1,6}\s+E-(\d\d)\b", self.read("paper/errata.md"), flags=re.M))
        self.references = set(re.findall(r"^\*\*\[([A-Za-z0-9]+)\]\*\*", self.read("paper/references.md"),
                                         flags=re.M))

    def markdown(self) -> str:
        chunks = []
        for block in self.blocks:
            if block[0] == "raw":
                chunks.append(block[1])
                continue
            _, pid, cls, base, text, opt = block
            text = self.excerpt_captions(text)
            text = self.anchors(text, base, opt["equations"])
            text = self.rewrite(text, base, opt["eq_links"])
            text = shift_headings(text, opt["level"], opt["prefix"])
            if text.startswith("#"):
                # The piece's heading goes before its div, with the piece's id:
                # pandoc's table of contents sees only headings outside divs.
                head, _, rest = text.partition("\n")
                if opt["note"]:
                    rest = f"*{opt['note']}*\n{rest}"
                chunks.append(f"{head} {{#{pid}}}\n\n::: {{.{cls}}}\n{rest}\n:::")
            else:
                if opt["note"]:
                    text = f"*{opt['note']}*\n\n{text}"
                chunks.append(f"::: {{#{pid} .{cls}}}\n{text}\n:::")
        return "\n\n".join(chunks) + "\n"

    # ---- rendering ---------------------------------------------------------
    def revision(self) -> str:
        run = subprocess.run(["git", "-C", str(self.root), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=False)
        return run.stdout.strip() or "unknown"

    def render(self) -> int:
        book_md = self.out / "book.md"
        book_md.write_text(self.markdown(), encoding="utf-8")
        style = self.out / "style.html"
        style.write_text((Path(__file__).parent / "style.html").read_text(encoding="utf-8"),
                         encoding="utf-8")
        html = self.out / "index.html"
        cmd = [self.pandoc, str(book_md), "-f", READER, "-t", "html5", "--standalone", "--toc",
               "--toc-depth=2", "--mathml", "--include-in-header", str(style),
               "--metadata", f"title={self.title}",
               "--metadata", f"subtitle=The walk-through of isph-gate as a book (revision {self.revision()})",
               "--metadata", "lang=en", "-o", str(html)]
        run = subprocess.run(cmd, capture_output=True, text=True, check=False)
        sys.stderr.write(run.stderr)
        if run.returncode != 0:
            print(f"make_book.py: pandoc failed (exit {run.returncode})", file=sys.stderr)
            return 1
        if "Could not convert TeX math" in run.stderr:
            print("make_book.py: pandoc could not convert some TeX to MathML (above)", file=sys.stderr)
            return 1
        for item in self.missing:
            warn(f"does not resolve: {item}")
        print(f"make_book.py: {html} ({len(self.blocks)} blocks, {len(self.images)} images)")
        return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--root", required=True, type=Path, help="the source tree")
    parser.add_argument("--out", required=True, type=Path, help="the book's directory (build tree)")
    parser.add_argument("--pandoc", default="pandoc")
    args = parser.parse_args()
    root, out = args.root.resolve(), args.out.resolve()
    if out == root or root.is_relative_to(out) or out.is_relative_to(root / "paper") \
            or out.is_relative_to(root / "src"):
        print(f"make_book.py: refusing to write the book into {out}: it belongs in the build tree",
              file=sys.stderr)
        return 2
    if out.exists():
        if not (out / MARKER).exists():
            print(f"make_book.py: {out} exists and is not a book directory ({MARKER} missing); "
                  "not clearing it", file=sys.stderr)
            return 2
        shutil.rmtree(out)
    out.mkdir(parents=True)
    (out / MARKER).write_text("written by paper/book/make_book.py; cleared on every build\n")
    book = Book(root, out, args.pandoc)
    book.collect_targets()
    book.plan()
    status = book.render()
    shutil.rmtree(out / "excerpts", ignore_errors=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
