#!/usr/bin/env python3
"""Rewrite the key tables of docs/scenario.md from the declarations.

Each `<!-- demix keys SECTION: begin -->` ... `<!-- demix keys SECTION: end -->`
block gets what `demix keys SECTION --alone` prints (the test
Cli.TheDeclaredKeysInTheDocsAreCurrent checks that they agree).

Usage: scripts/update-key-docs.py [DEMIX]   (default: build/demix)
"""
import pathlib
import re
import subprocess
import sys

root = pathlib.Path(__file__).resolve().parent.parent
demix = sys.argv[1] if len(sys.argv) > 1 else str(root / "build" / "demix")
doc = root / "docs" / "scenario.md"
text = doc.read_text()


def table(match):
    section = match.group(1)
    out = subprocess.run([demix, "keys", section, "--alone"], check=True, capture_output=True, text=True).stdout
    return f"<!-- demix keys {section}: begin -->\n{out}<!-- demix keys {section}: end -->"


new = re.sub(r"<!-- demix keys ([a-z_.]+): begin -->\n.*?<!-- demix keys \1: end -->", table, text, flags=re.S)
if new != text:
    doc.write_text(new)
    print(f"{doc}: key tables rewritten")
