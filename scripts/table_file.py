"""The one writer of the two-column tables the scripts make (scripts/burst.py,
scripts/long-period.py): lines to a file, or to standard output for "-"."""
import sys


def write_lines(path, lines):
    text = "\n".join(lines) + "\n"
    if path == "-":
        sys.stdout.write(text)
    else:
        with open(path, "w") as f:
            f.write(text)
