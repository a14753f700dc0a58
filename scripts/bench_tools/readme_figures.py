#!/usr/bin/env python3
"""Copies the measured tables from bench-results/*.md into README.md, so no README figure is typed by hand.

README.md marks each copied block:

    <!-- figures: bench-results/posegraph.md table=1 where="start=chordal" columns="file|poses|ours CPU s" -->
    ...the copy, rewritten by this script...
    <!-- /figures -->

Options of a marker (all optional):
  table=N        the N-th Markdown table of the file (1-based; default 1); table=all for every table with
                 the headings between them
  columns="A|B"  only these columns (by header text), in this order
  where="C=V"    only the rows whose column C equals V (several conditions separated by ';')
  notes=yes      also the paragraphs after the table (up to the next table or heading)
  provenance=no  leave out the provenance lines (a second block from the same file)
  relabel="A=>B" a cell that reads A exactly reads B (several separated by ';'): a label a benchmark
                 printed before it was renamed, for results measured before the rename; figures are
                 never relabelled (a cell that parses as a number is refused)

The copy always starts with the file's "Measured by ..." and "Machine: ..." lines (revision, date, load)
and, when the file has one, its "Command: ..." line, so a reader sees where the figures come from.

usage: readme_figures.py [--check] [README] ; --check exits 1 (and names the block) when README differs
from what the bench-results files say, without writing anything.
"""
import os
import re
import shlex
import sys

MARKER = re.compile(r"^<!-- figures: (\S+)(.*?)-->\s*$")
END = "<!-- /figures -->"


class FiguresError(Exception):
    pass


def split_row(line):
    cells = line.strip().strip("|").split("|")
    return [c.strip() for c in cells]


def tables_of(lines):
    """Markdown tables as (heading_lines_before, rows, notes_after): rows are the raw table lines, notes the
    paragraphs after the table up to the next table or heading."""
    tables, current, headings = [], None, []
    in_table = False
    for line in lines:
        text = line.rstrip("\n")
        if text.startswith("|"):
            if not in_table:
                current = (list(headings), [], [])
                tables.append(current)
                headings = []
                in_table = True
            current[1].append(text)
            continue
        in_table = False
        if text.startswith("#"):
            current = None
            if not text.startswith("# "):
                headings.append(text)
        elif current is not None:
            current[2].append(text.rstrip())
    for _, _, notes in tables:
        while notes and not notes[-1]:
            notes.pop()
        while notes and not notes[0]:
            notes.pop(0)
    return tables


def relabelled(cells, relabel, source):
    """The cells with each label of relabel ("A=>B;C=>D") replaced; a number is never a label."""
    pairs = []
    for item in [r for r in relabel.split(";") if r.strip()]:
        if "=>" not in item:
            raise FiguresError(f"{source}: relabel '{item}' is not OLD=>NEW")
        old, new = (x.strip() for x in item.split("=>", 1))
        try:
            float(old)
            raise FiguresError(f"{source}: relabel '{old}' is a number: figures are copied, never rewritten")
        except ValueError:
            pass
        pairs.append((old, new))
    mapping = dict(pairs)
    return [mapping.get(c, c) for c in cells]


def select(rows, columns, where, source, relabel=""):
    header = split_row(rows[0])
    body = rows[2:]
    keep_rows = []
    conditions = []
    for cond in [c for c in where.split(";") if c.strip()]:
        if "=" not in cond:
            raise FiguresError(f"{source}: where condition '{cond}' is not COLUMN=VALUE")
        name, value = cond.split("=", 1)
        if name.strip() not in header:
            raise FiguresError(f"{source}: no column '{name.strip()}' (columns: {', '.join(header)})")
        conditions.append((header.index(name.strip()), value.strip()))
    for row in body:
        cells = split_row(row)
        if all(i < len(cells) and cells[i] == v for i, v in conditions):
            keep_rows.append(relabelled(cells, relabel, source) if relabel else cells)
    if not columns:
        picked = list(range(len(header)))
    else:
        picked = []
        for name in columns.split("|"):
            if name.strip() not in header:
                raise FiguresError(f"{source}: no column '{name.strip()}' (columns: {', '.join(header)})")
            picked.append(header.index(name.strip()))
    align = split_row(rows[1])

    def line(cells):
        return "| " + " | ".join(cells[i] if i < len(cells) else "" for i in picked) + " |"

    out = [line(header), "|" + "|".join(align[i] if i < len(align) else "---" for i in picked) + "|"]
    out += [line(cells) for cells in keep_rows]
    if not keep_rows:
        raise FiguresError(f"{source}: no row matches where=\"{where}\"")
    return out


def render(repo, path, options):
    source = os.path.join(repo, path)
    if not os.path.isfile(source):
        raise FiguresError(f"{path}: no such file (run scripts/bench for its area)")
    with open(source, encoding="utf-8") as f:
        lines = f.readlines()
    provenance = [l.rstrip("\n") for l in lines if l.startswith(("Measured by ", "Machine: ", "Command: "))]
    if not any(l.startswith("Measured by ") for l in provenance):
        raise FiguresError(f"{path}: no 'Measured by' line: not a table written by scripts/bench")
    tables = tables_of(lines)
    if not tables:
        raise FiguresError(f"{path}: no table")
    which = options.get("table", "1")
    out = []
    if options.get("provenance", "yes") != "no":
        # "Measured by" and "Machine" read as one paragraph, "Command" as the next.
        measured = [p for p in provenance if not p.startswith("Command: ")]
        command = [p for p in provenance if p.startswith("Command: ")]
        out += measured + [""]
        if command:
            out += command + [""]
    if which == "all":
        for headings, rows, notes in tables:
            for h in headings:  # a file's "## section" becomes an italic line, not a README heading
                out += ["*" + h.lstrip("#").strip() + "*", ""]
            out += select(rows, options.get("columns", ""), options.get("where", ""), path, options.get("relabel", "")) + [""]
            if options.get("notes") == "yes" and notes:
                out += notes + [""]
        out.pop()
    else:
        n = int(which)
        if not 1 <= n <= len(tables):
            raise FiguresError(f"{path}: table={n} but the file has {len(tables)} table(s)")
        out += select(tables[n - 1][1], options.get("columns", ""), options.get("where", ""), path, options.get("relabel", ""))
        if options.get("notes") == "yes" and tables[n - 1][2]:
            out += [""] + tables[n - 1][2]
    return out


def rewrite(readme_lines, repo):
    out, i, blocks = [], 0, 0
    while i < len(readme_lines):
        line = readme_lines[i]
        m = MARKER.match(line)
        out.append(line)
        i += 1
        if not m:
            continue
        blocks += 1
        options = dict(tok.split("=", 1) for tok in shlex.split(m.group(2)) if "=" in tok)
        start = i
        while i < len(readme_lines) and readme_lines[i].rstrip("\n") != END:
            i += 1
        if i == len(readme_lines):
            raise FiguresError(f"README line {start}: '{m.group(1)}' block has no {END}")
        out += [l + "\n" for l in render(repo, m.group(1), options)]
        out.append(readme_lines[i])
        i += 1
    return out, blocks


def main(argv):
    check = "--check" in argv
    args = [a for a in argv if a != "--check"]
    repo = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    readme = args[0] if args else os.path.join(repo, "README.md")
    with open(readme, encoding="utf-8") as f:
        lines = f.readlines()
    try:
        new, blocks = rewrite(lines, repo)
    except FiguresError as e:
        print(f"readme_figures: {e}", file=sys.stderr)
        return 1
    if check:
        if new != lines:
            for n, (a, b) in enumerate(zip(lines, new), 1):
                if a != b:
                    print(f"readme_figures: {readme} line {n} differs from bench-results:\n  README: {a.rstrip()}\n"
                          f"  bench:  {b.rstrip()}\nrun scripts/bench_tools/readme_figures.py to copy the tables",
                          file=sys.stderr)
                    break
            else:
                print(f"readme_figures: {readme} differs in length from what bench-results gives", file=sys.stderr)
            return 1
        print(f"readme_figures: {blocks} blocks in {readme} match bench-results")
        return 0
    if new != lines:
        with open(readme, "w", encoding="utf-8") as f:
            f.writelines(new)
    print(f"readme_figures: {blocks} blocks copied into {readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
