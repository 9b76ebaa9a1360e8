"""A policy directory read the way learning::loadPolicy reads it (include/yamabico_rl/learning/policy.h),
for the Python tools (yamabico_analyze, yamabico_policy_search), which import it from beside themselves.

q_table.txt: "yamabico_q_table V", "vision_states N", "sonar_states N", "actions 9", "map FILE",
version 2 only "config HASH" (the content hash of the config.yaml saved with it, or "none"), "values",
one row of 9 values per state, "end". The table's config is config.yaml when its hash agrees, else
config.prev.yaml (a save that changed the config, killed before its table); version 1 takes
config.prev.yaml when there, else config.yaml. The backward actions are masked when that config has
train/learning/reverse_actions false.
"""
import os

import yaml

NUM_ACTIONS = 9
NEAR_CODES = 128                # the last 128 sonar states are the near zone's codes
REVERSE_ACTIONS = (0, 1, 3)     # Bw/Bw, Bw/St, St/Bw: LearnConfig::actionMask() without reverse actions
# include/yamabico_rl/learning/state_space.h: index = (left + 1) * 3 + (right + 1), levels -1 Bw, 0 St, 1 Fw.
LEVEL_NAMES = {-1: "Bw", 0: "St", 1: "Fw"}
ACTION_NAMES = ["%s/%s" % (LEVEL_NAMES[a // 3 - 1], LEVEL_NAMES[a % 3 - 1]) for a in range(NUM_ACTIONS)]
VERSIONS = ("1", "2")


class PolicyDirError(Exception):
    """A policy directory that cannot be used; the message names the file."""


def content_hash(data):
    """learning::contentHash: 64-bit FNV-1a of the bytes, as 16 hex digits."""
    h = 1469598103934665603
    for c in data:
        h = ((h ^ c) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def read_bytes(path):
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError:
        return None


def table_config(d, qpath, config_hash):
    """The text of the config a table was saved with; "" when none (see the module's text)."""
    cpath, prev = os.path.join(d, "config.yaml"), os.path.join(d, "config.prev.yaml")
    if config_hash is None:
        data = read_bytes(prev)
        data = read_bytes(cpath) if data is None else data
        return (data or b"").decode("utf-8", "replace")
    if config_hash == "none":
        return ""
    data = read_bytes(cpath)
    if data is None:
        raise PolicyDirError("cannot read %s, the configuration %s was trained under" % (cpath, qpath))
    if content_hash(data) != config_hash:
        previous = read_bytes(prev)
        if previous is None or content_hash(previous) != config_hash:
            raise PolicyDirError("%s is not the configuration %s was saved with (its hash is %s, the table names %s): "
                                 "it was edited or replaced; restore it, or save the policy again"
                                 % (cpath, qpath, content_hash(data), config_hash))
        data = previous
    return data.decode("utf-8", "replace")


def masked_actions(config):
    """The actions the policy never chooses: the backward ones when train/learning/reverse_actions is
    false in the text of its config (learning::trainSetupToYaml's layout)."""
    try:
        doc = yaml.safe_load(config) if config else None
    except yaml.YAMLError as e:
        raise PolicyDirError("the policy's config.yaml is not YAML: %s" % e)
    learning = ((doc or {}).get("train") or {}).get("learning") or {} if isinstance(doc, dict) else {}
    return REVERSE_ACTIONS if isinstance(learning, dict) and learning.get("reverse_actions") is False else ()


class Table:
    """A checked q_table.txt and the config it was saved with."""

    def __init__(self, directory, qpath, version, vision, sonar, actions, map_name, config_hash, config, values):
        self.directory, self.qpath, self.version = directory, qpath, version
        self.vision, self.sonar, self.actions = vision, sonar, actions
        self.map_name, self.config_hash, self.config = map_name, config_hash, config
        self.values = values  # vision * sonar * actions floats, state by state

    def rows(self):
        """One list of the 9 values per state."""
        a = self.actions
        return [self.values[i:i + a] for i in range(0, len(self.values), a)]

    def allowed(self):
        """The actions the policy may choose, in index order."""
        masked = masked_actions(self.config)
        return [a for a in range(self.actions) if a not in masked]

    def header(self):
        """The header lines up to and including "values", as savePolicy writes them."""
        lines = ["yamabico_q_table %s" % self.version, "vision_states %d" % self.vision,
                 "sonar_states %d" % self.sonar, "actions %d" % self.actions, "map %s" % self.map_name]
        if self.config_hash is not None:
            lines.append("config %s" % self.config_hash)
        return lines + ["values"]


def read_table(d):
    """The table of policy directory d with its config; PolicyDirError naming the file otherwise."""
    if not os.path.isdir(d):
        raise PolicyDirError("no policy directory '%s'" % d)
    qpath = os.path.join(d, "q_table.txt")
    try:
        with open(qpath) as f:
            tokens = [t for line in f if not line.lstrip().startswith("#") for t in line.split()]
    except OSError as e:
        raise PolicyDirError("no policy at '%s' (cannot read %s: %s); train one with ./yamabico train --out %s"
                             % (d, qpath, e.strerror or e, d))
    except UnicodeDecodeError:
        raise PolicyDirError("%s: not a yamabico Q table (not text)" % qpath)

    def fail(what):
        return PolicyDirError("%s: %s" % (qpath, what))

    pos = [0]

    def take():
        if pos[0] >= len(tokens):
            raise fail("truncated header")
        pos[0] += 1
        return tokens[pos[0] - 1]

    def keyed(key):
        if take() != key:
            raise fail("expected '%s N'" % key)
        v = take()
        try:
            return int(v)
        except ValueError:
            raise fail("malformed %s '%s'" % (key, v))

    if not tokens or take() != "yamabico_q_table":
        raise fail("not a yamabico Q table")
    version = take()
    if version not in VERSIONS:
        raise fail("version %s (this tool reads %s)" % (version, " and ".join(VERSIONS)))
    vision = keyed("vision_states")
    sonar = keyed("sonar_states")
    actions = keyed("actions")
    if take() != "map":
        raise fail("expected 'map FILE'")
    map_name = take()
    config_hash = None
    if version == "2":
        if take() != "config":
            raise fail("expected 'config HASH'")
        config_hash = take()
    if take() != "values":
        raise fail("expected 'values'")
    if vision < 1 or vision > 1000 or actions != NUM_ACTIONS or sonar <= NEAR_CODES or sonar > 1000000:
        raise fail("implausible dimensions %d x %d x %d (%d actions, more than %d sonar states)"
                   % (vision, sonar, actions, NUM_ACTIONS, NEAR_CODES))
    if "/" in map_name:
        raise fail("map name must be a file in the policy directory")
    n = vision * sonar * actions
    body = tokens[pos[0]:]
    if len(body) != n + 1 or body[n] != "end":
        got = len(body) - (1 if body and body[-1] == "end" else 0)
        raise fail("truncated or too many values: %d values for %d x %d x %d = %d, then 'end'"
                   % (got, vision, sonar, actions, n))
    try:
        values = [float(t) for t in body[:n]]
    except ValueError as e:
        raise fail("malformed value (%s)" % e)
    for i, v in enumerate(values):
        if v != v or v in (float("inf"), float("-inf")):
            raise fail("non-finite value at (%d, %d)" % (i // actions, i % actions))
    config = table_config(d, qpath, config_hash)
    return Table(d, qpath, version, vision, sonar, actions, map_name, config_hash, config, values)
