"""docs/LAUNCH.md is what scripts/yamabico_launch_doc.py makes of the launch files, every settable
argument has a doc, and the sim launch table of docs/USAGE.md names every argument sim.launch has."""
import os
import re
import shutil
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import yamabico_launch_doc as launch_doc  # noqa: E402


def test_the_page_is_up_to_date():
    with open(os.path.join(ROOT, launch_doc.PAGE), encoding="utf-8") as f:
        on_disk = f.read()
    assert on_disk == launch_doc.page(os.path.join(ROOT, "launch")), \
        "docs/LAUNCH.md is stale: run scripts/yamabico_launch_doc.py --write"


def test_every_launch_file_and_argument_is_on_the_page():
    text = launch_doc.page(os.path.join(ROOT, "launch"))
    files = sorted(f for f in os.listdir(os.path.join(ROOT, "launch")) if f.endswith(".launch"))
    assert len(files) >= 10
    for f in files:
        assert "## `%s`" % f in text
        _, args = launch_doc.describe(os.path.join(ROOT, "launch", f))
        for name, _, doc in args:
            assert doc
            assert "| `%s` |" % name in text
    # the shipped launch files' arguments, as a user sets them
    _, sim_args = launch_doc.describe(os.path.join(ROOT, "launch", "sim.launch"))
    names = [a[0] for a in sim_args]
    assert {"rviz", "seed", "policy", "controller", "respawn", "lockstep"} <= set(names)
    assert "with_policy" not in names and "map_used" not in names  # computed (value=), not settable


def test_the_usage_page_lists_every_sim_launch_argument():
    with open(os.path.join(ROOT, "docs", "USAGE.md"), encoding="utf-8") as f:
        readme = f.read()
    _, sim_args = launch_doc.describe(os.path.join(ROOT, "launch", "sim.launch"))
    for name, _, _ in sim_args:
        assert re.search(r"^\| `%s` \|" % re.escape(name), readme, re.M), \
            "docs/USAGE.md's sim.launch table lacks `%s`" % name


def test_an_argument_without_doc_is_refused_by_name(tmp_path):
    launch = tmp_path / "launch"
    launch.mkdir()
    (launch / "a.launch").write_text('<!-- A file. More. -->\n<launch>\n  <arg name="x" default="1" doc="the x"/>\n'
                                     '  <arg name="y" default="2"/>\n</launch>\n')
    with pytest.raises(launch_doc.LaunchDocError, match=r"a\.launch: argument 'y' has no doc"):
        launch_doc.page(str(launch))
    (launch / "a.launch").write_text('<launch>\n  <arg name="x" default="1" doc="the x"/>\n</launch>\n')
    with pytest.raises(launch_doc.LaunchDocError, match="no comment before <launch>"):
        launch_doc.page(str(launch))
    (launch / "a.launch").write_text('<!-- A file -->\n<launch>\n  <arg name="x" default="1" doc="the x"\n</launch>\n')
    with pytest.raises(launch_doc.LaunchDocError, match=r"a\.launch: "):
        launch_doc.page(str(launch))


def test_write_makes_the_page_and_the_script_reports_errors(tmp_path):
    root = tmp_path / "pkg"
    shutil.copytree(os.path.join(ROOT, "launch"), str(root / "launch"))
    (root / "docs").mkdir()
    script = os.path.join(ROOT, "scripts", "yamabico_launch_doc.py")
    r = subprocess.run([sys.executable, script, "--write", "--root", str(root)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(ROOT, launch_doc.PAGE), encoding="utf-8") as f:
        assert (root / "docs" / "LAUNCH.md").read_text() == f.read()
    assert not (root / "docs" / "LAUNCH.md.tmp").exists()
    (root / "launch" / "bad.launch").write_text('<!-- Bad. -->\n<launch><arg name="z" default=""/></launch>\n')
    r = subprocess.run([sys.executable, script, "--root", str(root)], capture_output=True, text=True)
    assert r.returncode != 0
    assert "bad.launch: argument 'z' has no doc" in r.stderr
