#!/usr/bin/env python3
"""Rewrites the generated part of docs/cli.md from `lpv help --markdown`.

usage: python3 tests/cli/update_cli_reference.py PATH/TO/lpv
tests/cli/cli_reference_test.cc fails until this has been run after a change
to the command definitions (lpv/cli/command_spec.cc).
"""
import pathlib
import subprocess
import sys

BEGIN = "<!-- BEGIN GENERATED: lpv help --markdown -->\n"
END = "<!-- END GENERATED -->"


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    reference = subprocess.run([sys.argv[1], "help", "--markdown"], check=True, capture_output=True,
                               text=True).stdout
    path = pathlib.Path(__file__).resolve().parents[2] / "docs" / "cli.md"
    text = path.read_text()
    start = text.index(BEGIN) + len(BEGIN)
    end = text.index(END)
    path.write_text(text[:start] + reference + text[end:])
    print(f"{path}: reference rewritten ({len(reference)} characters)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
