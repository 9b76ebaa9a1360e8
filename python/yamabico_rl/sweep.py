"""./yamabico sweep GRID.yaml --out DIR [--address ADDR]: train + evaluate for every point of a grid of config
overrides x seeds, each (point, seed) one Ray Tune trial: on this machine's cores by default, on a Ray cluster
with --address (docs/PYTHON.md).

GRID.yaml::

    overrides:                          # config key (FILE.yaml:section/key) -> the values to try
      train.yaml:learning/lambda: [0.0, 0.95]
      sim.yaml:sonar/corner_echo_range: [0.0, 0.5]
    seeds: [1, 2, 3]
    train_args: [--max-episodes, 3000]  # extra arguments of ./yamabico train
    evaluate_args: [--scenarios, eval.yaml]   # extra arguments of ./yamabico evaluate

The grid is the product of the override lists; every point runs with every seed. A trial copies the config
directory (--config-dir, default the package's config/) into DIR/trials/ID/config with its overrides, runs
``yamabico_train --seed S --config-dir ... --out DIR/trials/ID/policy`` and ``yamabico_evaluate --policy ...``
and keeps both JSON lines in DIR/trials/ID/result.json. Without --scenarios in evaluate_args the evaluation set
is DIR/evaluation_scenarios.yaml, 200 scenarios of seed 12345 (not a training stream: those are seeded by
the trial seeds).

DIR/results.csv has one row per trial (the overrides, the seed, the training and the evaluation figures;
no wall times, so the same point and seed give the same row: they are in DIR/timings.csv), DIR/plot.png the
evaluation success rate per point with its seeds. A failed trial is reported (status "failed" and the
error in its row) and the others go on. A sweep run again with the same DIR runs only the trials that have
no result yet (a killed sweep resumes; a failed trial is tried again); DIR remembers its grid and refuses
another one.
"""
import argparse
import csv
import io
import itertools
import json
import os
import re
import shutil
import subprocess
import sys
import time

import yaml

GRID_KEYS = ("overrides", "seeds", "train_args", "evaluate_args")
KEY_RE = re.compile(r"^([A-Za-z0-9_.-]+\.yaml):([A-Za-z0-9_]+(?:/[A-Za-z0-9_]+)*)$")
TRAIN_FIELDS = ("episodes", "steps", "success_rate", "best_success_rate", "reached_target")
EVAL_FIELDS = ("scenarios", "success_rate", "collision_rate", "timeout_rate", "mean_steps", "mean_path_ratio")
OWN_TRAIN_ARGS = ("--seed", "--out", "--config-dir", "--config")
OWN_EVALUATE_ARGS = ("--policy", "--config-dir")
DEFAULT_EVAL = {"count": 200, "seed": 12345}


class GridError(ValueError):
    """A grid file that cannot be run."""


def log(msg):
    print(f"sweep: {msg}", file=sys.stderr, flush=True)


def write_atomically(path, text):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


# --- the grid --------------------------------------------------------------------------------------------

def _lookup(tree, path):
    node = tree
    for part in path.split("/"):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return not isinstance(node, (dict, list))


def _scalar(v):
    return isinstance(v, (bool, int, float, str)) and not (isinstance(v, float) and v != v)


def load_grid(path, config_dir):
    """The grid of GRID.yaml, checked against the config files of config_dir; raises GridError."""
    try:
        with open(path) as f:
            g = yaml.safe_load(f)
    except OSError as e:
        raise GridError(f"cannot read {path}: {e.strerror}") from None
    except yaml.YAMLError as e:
        raise GridError(f"{path}: not YAML: {e}") from None
    if not isinstance(g, dict):
        raise GridError(f"{path}: expected a map with {', '.join(GRID_KEYS)}")
    unknown = [k for k in g if k not in GRID_KEYS]
    if unknown:
        raise GridError(f"{path}: unknown key(s) {unknown} (allowed: {', '.join(GRID_KEYS)})")
    overrides = g.get("overrides") or {}
    if not isinstance(overrides, dict):
        raise GridError(f"{path}: overrides must map FILE.yaml:section/key to a list of values")
    files = {}
    for key, values in overrides.items():
        m = KEY_RE.match(str(key))
        if not m:
            raise GridError(f"{path}: override key {key!r} is not FILE.yaml:section/key (e.g. train.yaml:learning/lambda)")
        fname, keypath = m.groups()
        cfile = os.path.join(config_dir, fname)
        if fname not in files:
            if not os.path.isfile(cfile):
                raise GridError(f"{path}: override {key!r}: there is no {fname} in {config_dir}")
            with open(cfile) as f:
                files[fname] = yaml.safe_load(f) or {}
        if not _lookup(files[fname], keypath):
            raise GridError(f"{path}: override {key!r}: {fname} has no key {keypath}")
        if not isinstance(values, list) or not values or not all(_scalar(v) for v in values):
            raise GridError(f"{path}: override {key!r} needs a non-empty list of plain values")
        if len(set(map(repr, values))) != len(values):
            raise GridError(f"{path}: override {key!r} lists a value twice")
    seeds = g.get("seeds", [1])
    if (not isinstance(seeds, list) or not seeds or
            not all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s <= 2147483647 for s in seeds)):
        raise GridError(f"{path}: seeds must be a non-empty list of integers in 0..2147483647")
    if len(set(seeds)) != len(seeds):
        raise GridError(f"{path}: seeds lists a seed twice")
    args = {}
    for name, own in (("train_args", OWN_TRAIN_ARGS), ("evaluate_args", OWN_EVALUATE_ARGS)):
        a = g.get(name) or []
        if not isinstance(a, list) or not all(_scalar(x) for x in a):
            raise GridError(f"{path}: {name} must be a list of arguments")
        a = [str(x) for x in a]
        taken = [x for x in a if x in own]
        if taken:
            raise GridError(f"{path}: {name} may not give {', '.join(taken)}: the sweep sets it for each trial")
        args[name] = a
    ev = args["evaluate_args"]
    for i, x in enumerate(ev[:-1]):  # the scenario file as an absolute path: trials run elsewhere
        if x == "--scenarios":
            f = os.path.join(os.path.dirname(os.path.abspath(path)), ev[i + 1]) if not os.path.isabs(ev[i + 1]) else ev[i + 1]
            if not os.path.isfile(f):
                raise GridError(f"{path}: evaluate_args: no scenario file {ev[i + 1]}")
            ev[i + 1] = os.path.abspath(f)
    return {"overrides": {str(k): list(v) for k, v in overrides.items()}, "seeds": seeds,
            "train_args": args["train_args"], "evaluate_args": ev}


def points(grid):
    keys = list(grid["overrides"])
    return [dict(zip(keys, combo)) for combo in itertools.product(*(grid["overrides"][k] for k in keys))]


def _short(key):
    return key.split(":", 1)[1].split("/")[-1]


def point_label(point, keys=None):
    """name=value of the overrides in `keys` (all when None)."""
    items = [(k, v) for k, v in point.items() if keys is None or k in keys]
    return ", ".join(f"{_short(k)}={v}" for k, v in items) or "(no overrides)"


def trial_specs(grid, out, config_dir, tools):
    specs = []
    for i, p in enumerate(points(grid)):
        for s in grid["seeds"]:
            tid = f"p{i:03d}_s{s}"
            specs.append({"id": tid, "point": i, "overrides": p, "seed": s, "dir": os.path.join(out, "trials", tid),
                          "config_dir": config_dir, "tools": tools, "train_args": grid["train_args"],
                          "evaluate_args": grid["evaluate_args"]})
    return specs


# --- one trial -------------------------------------------------------------------------------------------

class TrialError(RuntimeError):
    pass


def _set(tree, path, value):
    node = tree
    parts = path.split("/")
    for p in parts[:-1]:
        node = node[p]
    node[parts[-1]] = value


def _spec_key(spec):
    """What decides a trial's result (not where it runs)."""
    return {k: spec[k] for k in ("id", "overrides", "seed", "train_args", "evaluate_args")}


def _run_tool(cmd, logfile, what, ok_codes=(0,)):
    with open(logfile, "w") as err:
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=err, text=True)
    lines = [ln for ln in r.stdout.splitlines() if ln.strip()]
    if r.returncode not in ok_codes or not lines:
        with open(logfile) as f:
            tail = [ln.strip() for ln in f.read().splitlines() if ln.strip()]
        raise TrialError(f"{what} exited with status {r.returncode}: {tail[-1] if tail else 'no message'}")
    try:
        return json.loads(lines[-1])
    except json.JSONDecodeError:
        raise TrialError(f"{what} printed no JSON line last") from None


def finished_result(spec):
    """The trial's result when it finished earlier with this spec, else None."""
    try:
        with open(os.path.join(spec["dir"], "result.json")) as f:
            r = json.load(f)
    except (OSError, json.JSONDecodeError):
        return None
    return r if r.get("spec") == _spec_key(spec) else None


def run_trial(spec):
    """Trains and evaluates one (point, seed); writes DIR/trials/ID/result.json; raises TrialError."""
    t0 = time.time()
    d = spec["dir"]
    shutil.rmtree(d, ignore_errors=True)  # what a killed run left
    os.makedirs(d)
    try:
        cfg = os.path.join(d, "config")
        shutil.copytree(spec["config_dir"], cfg, ignore=shutil.ignore_patterns("policies"))
        by_file = {}
        for key, value in spec["overrides"].items():
            fname, keypath = key.split(":", 1)
            by_file.setdefault(fname, []).append((keypath, value))
        for fname, items in by_file.items():
            with open(os.path.join(cfg, fname)) as f:
                tree = yaml.safe_load(f) or {}
            for keypath, value in items:
                _set(tree, keypath, value)
            write_atomically(os.path.join(cfg, fname), "# " + fname + " with the sweep's overrides\n" +
                             yaml.safe_dump(tree, sort_keys=False))
        policy = os.path.join(d, "policy")
        tools = spec["tools"]
        train = _run_tool([os.path.join(tools, "yamabico_train"), "--seed", str(spec["seed"]), "--config-dir", cfg,
                           "--out", policy] + spec["train_args"], os.path.join(d, "train.log"), "train",
                          ok_codes=(0, 3))  # 3: ran to its end without reaching the target success rate
        evaluation = _run_tool([os.path.join(tools, "yamabico_evaluate"), "--policy", policy, "--config-dir", cfg] +
                               spec["evaluate_args"], os.path.join(d, "evaluate.log"), "evaluate")
    except TrialError as e:
        write_atomically(os.path.join(d, "error.txt"), str(e) + "\n")
        raise
    except Exception as e:  # a config copy that fails, a full disk: the trial fails, the sweep goes on
        write_atomically(os.path.join(d, "error.txt"), f"{type(e).__name__}: {e}\n")
        raise TrialError(str(e)) from None
    result = {"spec": _spec_key(spec), "train": train, "evaluate": evaluation, "trial_wall_s": time.time() - t0}
    write_atomically(os.path.join(d, "result.json"), json.dumps(result, indent=1) + "\n")
    return result


def _trainable(config):
    from ray import tune
    spec = config["spec"]
    r = run_trial(spec)
    tune.report({"trial": spec["id"], "eval_success_rate": float(r["evaluate"].get("success_rate", 0.0))})


# --- results ---------------------------------------------------------------------------------------------

def _row(spec, keys):
    row = {"trial": spec["id"], "point": spec["point"]}
    for k in keys:
        row[k] = spec["overrides"].get(k, "")
    row["seed"] = spec["seed"]
    r = finished_result(spec)
    if r is None:
        try:
            with open(os.path.join(spec["dir"], "error.txt")) as f:
                err = f.read().strip()
            row.update(status="failed", error=err)
        except OSError:
            row.update(status="not run", error="")
        return row, None
    row.update(status="ok", error="")
    for f in TRAIN_FIELDS:
        row[f"train_{f}"] = r["train"].get(f, "")
    for f in EVAL_FIELDS:
        row[f"eval_{f}"] = r["evaluate"].get(f, "")
    return row, r


def write_results(out, specs, grid):
    keys = list(grid["overrides"])
    cols = ["trial", "point"] + keys + ["seed", "status", "error"] + [f"train_{f}" for f in TRAIN_FIELDS] + \
        [f"eval_{f}" for f in EVAL_FIELDS]
    rows, timings = [], []
    for spec in specs:
        row, r = _row(spec, keys)
        rows.append(row)
        if r is not None:
            timings.append({"trial": spec["id"], "train_wall_s": r["train"].get("wall_s", ""),
                            "train_steps_per_s": r["train"].get("steps_per_s", ""), "trial_wall_s": round(r["trial_wall_s"], 3)})
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    write_atomically(os.path.join(out, "results.csv"), buf.getvalue())
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=["trial", "train_wall_s", "train_steps_per_s", "trial_wall_s"], lineterminator="\n")
    w.writeheader()
    w.writerows(timings)
    write_atomically(os.path.join(out, "timings.csv"), buf.getvalue())
    return rows


def write_plot(out, rows, grid):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    pts = points(grid)
    fig, ax = plt.subplots(figsize=(max(5.0, 1.2 * len(pts) + 2), 4.2))
    for i, p in enumerate(pts):
        vals = [float(r["eval_success_rate"]) for r in rows if r["point"] == i and r["status"] == "ok"]
        if not vals:
            ax.text(i, 0.02, "failed", ha="center", color="red", fontsize=8)
            continue
        ax.scatter([i] * len(vals), vals, color="tab:blue", s=18, alpha=0.7, zorder=3,
                   label="one seed" if i == 0 else None)
        m = float(np.mean(vals))
        ax.errorbar([i], [m], yerr=[[m - min(vals)], [max(vals) - m]], fmt="o", color="black", capsize=6, zorder=4,
                    label="mean, min-max over seeds" if i == 0 else None)
    varying = [k for k, v in grid["overrides"].items() if len(v) > 1]
    fixed = {k: v[0] for k, v in grid["overrides"].items() if len(v) == 1}
    ax.set_xticks(range(len(pts)))
    ax.set_xticklabels([point_label(p, varying) for p in pts], rotation=20 if len(pts) > 3 else 0,
                       ha="right" if len(pts) > 3 else "center", fontsize=8)
    ax.set_xlim(-0.5, len(pts) - 0.5)
    ax.set_ylim(0, 1)
    ax.set_ylabel("evaluation success rate")
    title = f"sweep: {len(pts)} points x {len(grid['seeds'])} seeds"
    if fixed:
        title += "; " + point_label(fixed)
    ax.set_title(title, fontsize=9)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    tmp = os.path.join(out, f".plot.{os.getpid()}.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, os.path.join(out, "plot.png"))


# --- the sweep -------------------------------------------------------------------------------------------

def _default_tools():
    from yamabico_rl.gym import tools_dir
    return tools_dir()


def _default_config_dir():
    from yamabico_rl.gym import default_config_dir
    return default_config_dir()


def _run_on_ray(todo, specs, args, out):
    os.environ.setdefault("RAY_AIR_NEW_OUTPUT", "0")
    os.environ.setdefault("TUNE_DISABLE_AUTO_CALLBACK_LOGGERS", "1")
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    import ray
    from ray import tune

    total, before = len(specs), len(specs) - len(todo)
    counts = {"ok": 0, "failed": 0}
    by_id = {s["id"]: s for s in todo}

    class Progress(tune.Callback):
        def on_trial_start(self, iteration, trials, trial, **info):
            s = trial.config["spec"]
            log(f"started {s['id']} ({point_label(s['overrides'])}, seed {s['seed']})")

        def on_trial_result(self, iteration, trials, trial, result, **info):
            counts["ok"] += 1
            done = before + counts["ok"] + counts["failed"]
            log(f"[{done}/{total}] {result['trial']} done: evaluation success {result['eval_success_rate']:.3f}")
            write_results(out, specs, args.grid)

        def on_trial_error(self, iteration, trials, trial, **info):
            counts["failed"] += 1
            s = by_id[trial.config["spec"]["id"]]
            try:
                with open(os.path.join(s["dir"], "error.txt")) as f:
                    why = f.read().strip()
            except OSError:
                why = "see " + str(trial.path)
            done = before + counts["ok"] + counts["failed"]
            log(f"[{done}/{total}] {s['id']} FAILED: {why}")
            write_results(out, specs, args.grid)

    init = {"include_dashboard": False, "logging_level": "ERROR", "log_to_driver": False}
    if args.address:
        init["address"] = args.address
        # the cluster's workers import yamabico_rl and run the tools from the same paths as here
        init["runtime_env"] = {"env_vars": {k: os.environ[k] for k in ("PYTHONPATH", "LD_LIBRARY_PATH", "YAMABICO_BIN")
                                            if k in os.environ}}
    else:
        # a Ray of its own: without "local", ray.init() joins a cluster already running on this machine
        init["address"] = "local"
        init["num_cpus"] = args.cpus
        init["object_store_memory"] = 100 * 1024 * 1024  # the trials pass only file names and figures
    log("starting Ray" + (f" at {args.address}" if args.address else f" on {args.cpus} local CPUs"))
    ray.init(**init)
    try:
        runs = os.path.join(out, "ray")
        name = f"run{len(os.listdir(runs)) if os.path.isdir(runs) else 0}"
        tuner = tune.Tuner(
            tune.with_resources(_trainable, {"cpu": args.cpus_per_trial}),
            param_space={"spec": tune.grid_search(todo)},
            tune_config=tune.TuneConfig(max_concurrent_trials=args.max_concurrent or None, reuse_actors=False),
            run_config=tune.RunConfig(name=name, storage_path=runs, verbose=0, callbacks=[Progress()],
                                      failure_config=tune.FailureConfig(max_failures=0)))
        tuner.fit()
    finally:
        ray.shutdown()


def main(argv=None):
    ap = argparse.ArgumentParser(prog="yamabico sweep", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("grid", help="GRID.yaml")
    ap.add_argument("--out", required=True, help="the sweep's directory (results.csv, plot.png, trials/)")
    ap.add_argument("--address", help="a Ray cluster (ray://HOST:10001 or HOST:6379); default: a local Ray on this machine")
    ap.add_argument("--config-dir", help="the config directory the overrides apply to (default: the package's)")
    ap.add_argument("--cpus", type=int, default=os.cpu_count() or 1, help="local CPUs for Ray (default: all)")
    ap.add_argument("--cpus-per-trial", type=float, default=1.0, help="CPUs Ray reserves per trial (default 1)")
    ap.add_argument("--max-concurrent", type=int, default=0, help="most trials at once (default: as the CPUs allow)")
    args = ap.parse_args(argv)
    t0 = time.time()
    config_dir = os.path.abspath(args.config_dir or _default_config_dir())
    try:
        if not os.path.isfile(os.path.join(config_dir, "train.yaml")):
            raise GridError(f"{config_dir} is not a config directory (no train.yaml)")
        grid = load_grid(args.grid, config_dir)
    except GridError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.cpus < 1 or args.cpus_per_trial <= 0 or args.max_concurrent < 0:
        ap.error("--cpus at least 1, --cpus-per-trial positive, --max-concurrent not negative")
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    tools = _default_tools()
    for t in ("yamabico_train", "yamabico_evaluate", "yamabico_scenarios"):
        if not os.access(os.path.join(tools, t), os.X_OK):
            print(f"error: no {t} in {tools} (build the package; YAMABICO_BIN names another place)", file=sys.stderr)
            return 2
    if "--scenarios" not in grid["evaluate_args"]:
        eval_file = os.path.join(out, "evaluation_scenarios.yaml")
        if not os.path.isfile(eval_file):
            log(f"writing the evaluation set {eval_file} ({DEFAULT_EVAL['count']} scenarios, seed {DEFAULT_EVAL['seed']})")
            subprocess.run([os.path.join(tools, "yamabico_scenarios"), "--count", str(DEFAULT_EVAL["count"]), "--seed",
                            str(DEFAULT_EVAL["seed"]), "--config", os.path.join(config_dir, "sim.yaml"),
                            "--out", eval_file], check=True, stdout=subprocess.DEVNULL)
        grid["evaluate_args"] = grid["evaluate_args"] + ["--scenarios", eval_file]
    record = {"grid": grid, "config_dir": config_dir}
    record_file = os.path.join(out, "sweep.json")
    if os.path.isfile(record_file):
        with open(record_file) as f:
            old = json.load(f)
        if old != record:
            print(f"error: {out} holds a sweep of another grid or config directory (sweep.json); "
                  "give another --out, or the same grid to resume it", file=sys.stderr)
            return 2
    else:
        write_atomically(record_file, json.dumps(record, indent=1) + "\n")
    args.grid = grid
    specs = trial_specs(grid, out, config_dir, tools)
    todo = [s for s in specs if finished_result(s) is None]
    log(f"{len(points(grid))} points x {len(grid['seeds'])} seeds = {len(specs)} trials; "
        f"{len(specs) - len(todo)} finished before, {len(todo)} to run")
    if todo:
        _run_on_ray(todo, specs, args, out)
    rows = write_results(out, specs, grid)
    write_plot(out, rows, grid)
    failed = [r["trial"] for r in rows if r["status"] != "ok"]
    summary = {"trials": len(specs), "ok": len(specs) - len(failed), "failed": len(failed),
               "finished_before": len(specs) - len(todo), "ran": len(todo), "failed_trials": failed,
               "results": os.path.join(out, "results.csv"), "plot": os.path.join(out, "plot.png"),
               "wall_s": round(time.time() - t0, 1)}
    log(f"{summary['ok']} of {len(specs)} trials ok" + (f", failed: {', '.join(failed)}" if failed else ""))
    print(json.dumps(summary))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
