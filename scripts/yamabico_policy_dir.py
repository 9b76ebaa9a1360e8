"""A policy directory for the Python tools (yamabico_analyze, yamabico_policy_search), read and written through
the package's own C++ (the `yamabico_policy` program: learning::loadPolicy, learning::saveTable), never
parsed here: whatever the loader refuses, these tools refuse with its message, and the action mask, the map
and the values are the ones q_policy and evaluate use. The tools import this module from beside themselves.
"""
import json
import os
import subprocess
import tempfile

HERE = os.path.dirname(os.path.realpath(__file__))
NUM_ACTIONS = 9
NEAR_CODES = 128                # the last 128 sonar states are the near zone's codes
# include/yamabico_rl/learning/state_space.h: index = (left + 1) * 3 + (right + 1), levels -1 Bw, 0 St, 1 Fw.
LEVEL_NAMES = {-1: "Bw", 0: "St", 1: "Fw"}
ACTION_NAMES = ["%s/%s" % (LEVEL_NAMES[a // 3 - 1], LEVEL_NAMES[a % 3 - 1]) for a in range(NUM_ACTIONS)]


class PolicyDirError(Exception):
    """A policy directory that cannot be used; the message is the loader's, naming the file."""


def program():
    """$YAMABICO_POLICY, else yamabico_policy beside this file (the install and devel spaces), else the package's."""
    candidates = [os.environ.get("YAMABICO_POLICY"), os.path.join(HERE, "yamabico_policy")]
    try:
        from roslib.packages import find_node
        candidates += find_node("yamabico_rl", "yamabico_policy") or []
    except Exception:  # no ROS environment: the other candidates only
        pass
    for exe in candidates:
        if exe and os.access(exe, os.X_OK):
            return exe
    raise PolicyDirError("yamabico_policy not found ($YAMABICO_POLICY, %s): build the package first" % HERE)


def run(args):
    """Runs yamabico_policy with args; its JSON last line, or PolicyDirError with its error message."""
    p = subprocess.run([program()] + list(args), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        lines = [l for l in p.stderr.splitlines() if l.startswith("error: ")]
        raise PolicyDirError(lines[0][len("error: "):] if lines else p.stderr.strip() or "yamabico_policy failed")
    return json.loads(p.stdout.strip().splitlines()[-1])


class Policy:
    """A policy as `yamabico_policy values` describes it: its kind, dimensions, map, record and action values."""

    def __init__(self, info):
        self.info = info
        self.directory = info["dir"]
        self.kind = info["kind"]
        self.vision, self.sonar, self.actions = info["vision_states"], info["sonar_states"], info["actions"]
        self.map = info["map"]              # file, cols, rows, nodes, max_range, prototypes (nodes x 7, normalised)
        self.config = info["config_yaml"]   # the configuration it was trained under ("" when none)
        self.values = [v for row in info["values"] for v in row]  # vision * sonar * actions, state by state
        self.settings = []                  # config changes for write_table ("train/learning/KEY=VALUE")

    def rows(self):
        """One list of the 9 values per state."""
        a = self.actions
        return [self.values[i:i + a] for i in range(0, len(self.values), a)]

    def allowed(self):
        """The actions the policy may choose, in index order."""
        return list(self.info["allowed_actions"])


def read_policy(d):
    """The policy in directory d, of any kind; PolicyDirError naming the problem otherwise."""
    if not os.path.isdir(d):
        raise PolicyDirError("no policy directory '%s'" % d)
    return Policy(run(["values", d]))


def read_table(d):
    """The table policy in directory d (policy_search changes table rows); PolicyDirError otherwise."""
    p = read_policy(d)
    if p.kind != "table":
        raise PolicyDirError("%s holds a %s policy; this tool works on tables" % (d, p.kind))
    return p


def write_table(like, dst, rows, settings=()):
    """A table policy at dst with these rows and the map and config of the table policy `like` (a Policy),
    the config changed by each of settings; written by learning::saveTable (atomic, the table last)."""
    fd, path = tempfile.mkstemp(prefix="yamabico_rows_", suffix=".json")
    try:
        with os.fdopen(fd, "w") as f:
            json.dump({"values": rows}, f)
        args = ["write-table", "--from", like.directory, "--values", path, "--out", dst]
        for s in list(like.settings) + list(settings):
            args += ["--set", s]
        return run(args)
    finally:
        os.unlink(path)
