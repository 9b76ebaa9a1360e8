#!/usr/bin/env python3
"""Writes docs/LAUNCH.md, the reference of every launch file's arguments, from the launch files.

Each launch file's first comment gives its description and each <arg name default doc> a row, so the
page cannot drift from the files: test/unit/test_launch_doc.py fails when the page is not what this
script makes of them, or when an argument has no doc. After changing a launch file:

    scripts/yamabico_launch_doc.py --write        # or without --write: print the page
"""
import argparse
import os
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAGE = os.path.join("docs", "LAUNCH.md")
PKG = "$(find yamabico_rl)/"

HEADER = """# Launch files and their arguments

Generated from the launch files (`scripts/yamabico_launch_doc.py --write`; `test_launch_doc` checks that
this page is up to date). Pass an argument as `name:=value`, through `./yamabico sim` and `./yamabico
robot` or to `roslaunch yamabico_rl FILE`; `roslaunch --ros-args yamabico_rl FILE` prints the same
list. Paths are relative to the package's share directory. The nodes' own parameters are the keys of
their files in `config/` (one comment per key, with its unit and range); a key that a node does not
know stops it at start-up.
"""


class LaunchDocError(Exception):
    pass


def cell(text):
    """One Markdown table cell: single line, pipes escaped, the package prefix dropped."""
    text = " ".join((text or "").replace(PKG, "").split())
    return text.replace("|", "\\|")


def describe(path):
    """(description, [(name, default or None, doc)]) of one launch file; raises LaunchDocError."""
    name = os.path.basename(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        root = ET.fromstring(text)
    except (ET.ParseError, OSError, UnicodeDecodeError) as e:
        raise LaunchDocError("%s: %s" % (name, e))
    start = text.find("<!--")
    if start < 0 or start > text.find("<launch"):
        raise LaunchDocError("%s: no comment before <launch> describing the file" % name)
    lines = []
    for line in text[start + 4:text.index("-->", start)].splitlines():
        if line.strip().startswith(("roslaunch ", "./yamabico ")):  # a usage line: the description ends
            break
        lines.append(line)
    comment = " ".join(" ".join(lines).split())
    end = comment.find(". ")
    description = (comment if end < 0 else comment[:end]).rstrip(".:") + "."
    args = []
    for a in root.iter("arg"):
        if "value" in a.attrib:  # computed inside the file, not settable
            continue
        doc = a.get("doc", "").strip()
        if not doc:
            raise LaunchDocError("%s: argument '%s' has no doc attribute" % (name, a.get("name")))
        args.append((a.get("name"), a.get("default"), doc))
    return description, args


def page(launch_dir):
    out = [HEADER]
    files = sorted(f for f in os.listdir(launch_dir) if f.endswith(".launch"))
    if not files:
        raise LaunchDocError("no .launch files in %s" % launch_dir)
    for f in files:
        description, args = describe(os.path.join(launch_dir, f))
        out.append("## `%s`\n\n%s\n" % (f, description))
        if not args:
            out.append("No arguments.\n")
            continue
        out.append("| argument | default | meaning |\n| --- | --- | --- |")
        for name, default, doc in args:
            shown = "(required)" if default is None else ("`%s`" % cell(default) if cell(default) else "empty")
            out.append("| `%s` | %s | %s |" % (name, shown, cell(doc)))
        out.append("")
    return "\n".join(out)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--write", action="store_true", help="write %s (atomically) instead of printing it" % PAGE)
    p.add_argument("--root", default=ROOT, help="the package's source directory")
    a = p.parse_args()
    try:
        text = page(os.path.join(a.root, "launch"))
    except LaunchDocError as e:
        sys.exit("yamabico_launch_doc: %s" % e)
    if not a.write:
        sys.stdout.write(text)
        return
    dest = os.path.join(a.root, PAGE)
    tmp = dest + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, dest)
    print(dest)


if __name__ == "__main__":
    main()
