#!/usr/bin/env python3
"""Turns a benchmark's plain-text output into Markdown: the leading key=value lines become a list
of settings, each block of aligned columns (a header line, then rows, cells separated by two or
more spaces, as the benchmarks' printf formats leave them) becomes a table, any other line a
paragraph line. Used by scripts/bench for the programs that print text tables (gui_bench,
flatten_garage_bench, refine_bench, bag_read_bench). Standard library only.

  text_tables.py OUTPUT.txt [--title-of-settings TEXT]
"""
import re
import sys

SPLIT = re.compile(r"\s{2,}")
NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?%?$")
SETTING = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*=")


def cells(line):
    return [c for c in SPLIT.split(line.strip()) if c != ""]


def is_table_line(line):
    return len(cells(line)) >= 2


def escape(cell):
    return cell.replace("|", "\\|")


def emit_table(block):
    header = cells(block[0])
    rows = []
    for line in block[1:]:
        if line[:1].isspace() and rows:
            # An indented line says more about the row above it: it joins that row's note.
            rows[-1].append(line.strip())
        else:
            rows.append(cells(line))
    width = max([len(header)] + [len(r) for r in rows])
    # Cells past the header's columns are remarks printed after a row.
    header += ["note"] + [""] * (width - len(header) - 1) if width > len(header) else []
    rows = [r + [""] * (width - len(r)) for r in rows]
    # Columns whose every filled cell is a number are right-aligned.
    align = []
    for k in range(width):
        filled = [r[k] for r in rows if r[k]]
        align.append("---:" if filled and all(NUMBER.match(c) for c in filled) else "---")
    out = ["| " + " | ".join(escape(c) for c in header) + " |", "|" + "|".join(align) + "|"]
    for r in rows:
        out.append("| " + " | ".join(escape(c) for c in r) + " |")
    return out


def convert(lines):
    out = []
    i = 0
    settings = []
    while i < len(lines) and SETTING.match(lines[i]):
        settings.append(lines[i])
        i += 1
    if settings:
        out.append("Settings printed by the program:")
        out.append("")
        out += ["- `%s`" % s for s in settings]
        out.append("")
    block = []
    # The header of the table a remark interrupted: rows after the remark continue that table.
    last_header = []

    def flush():
        if not block:
            return
        if len(block) >= 2 and is_table_line(block[0]):
            out.extend(emit_table(block))
            last_header[:] = [block[0]]
        else:
            out.extend(l.strip() + "  " for l in block)
        out.append("")
        block.clear()

    for line in lines[i:]:
        if not line.strip():
            flush()
            last_header.clear()
            continue
        # Lines that are not columns (a title, a remark, a summary) end the table above them, and a
        # table that starts below a title starts a block of its own.
        if block and is_table_line(block[0]) and not is_table_line(line) and not line.startswith(" "):
            flush()
        elif block and not is_table_line(block[0]) and is_table_line(line):
            flush()
            if last_header and len(cells(line)) == len(cells(last_header[0])):
                block.append(last_header[0])
        block.append(line)
    flush()
    while out and out[-1] == "":
        out.pop()
    return out


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: text_tables.py OUTPUT.txt")
    with open(sys.argv[1]) as f:
        lines = [l.rstrip("\n") for l in f]
    print("\n".join(convert(lines)))


if __name__ == "__main__":
    main()
