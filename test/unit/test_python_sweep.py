"""./yamabico sweep (python/yamabico_rl/sweep.py) on Ray Tune: a grid of 2 points x 2 seeds at 300 episodes
each, its results.csv, a sweep killed midway and resumed without rerunning finished trials, a trial rerun
giving the same row, grids that are refused, and on a Ray cluster (--address) a failed trial reported while
the others go on.
"""
import csv
import json
import os
import signal
import socket
import subprocess
import sys
import time

import pytest
import yaml

import yamabico_rl.gym as yg

EPISODES = 300


def sweep(grid, out, *extra, wait=True, timeout=900):
    cmd = [sys.executable, "-m", "yamabico_rl.sweep", str(grid), "--out", str(out)] + list(extra)
    if not wait:
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def rows(out):
    with open(os.path.join(out, "results.csv")) as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def eval_set(tmp_path_factory):
    d = tmp_path_factory.mktemp("eval")
    path = d / "eval.yaml"
    subprocess.run([os.path.join(yg.tools_dir(), "yamabico_scenarios"), "--count", "20", "--seed", "4242",
                    "--out", str(path)], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return path


def write_grid(path, eval_set, overrides):
    lines = ["overrides:"] + [f"  {k}: {v}" for k, v in overrides.items()]
    lines += ["seeds: [1, 2]", f"train_args: [--max-episodes, {EPISODES}]", f"evaluate_args: [--scenarios, {eval_set}]"]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_sweep_kill_resume_and_reproduce(tmp_path, eval_set):
    # exploration_steps: one value, the same for every point (a short exploration keeps the test short)
    grid = write_grid(tmp_path / "grid.yaml", eval_set,
                      {"train.yaml:learning/lambda": "[0.0, 0.95]", "train.yaml:exploration_steps": "[5000]"})
    out = tmp_path / "sweep"
    trials = out / "trials"
    # killed as soon as a first trial has finished
    p = sweep(grid, out, "--max-concurrent", "1", wait=False)
    deadline = time.time() + 600
    while time.time() < deadline and p.poll() is None:
        if trials.is_dir() and any((t / "result.json").is_file() for t in trials.iterdir()):
            break
        time.sleep(0.2)
    assert p.poll() is None, "the sweep ended before it could be killed: " + p.communicate()[1][-2000:]
    os.killpg(p.pid, signal.SIGKILL)
    p.communicate()
    finished = {t.name: (t / "result.json").stat().st_mtime_ns for t in trials.iterdir() if (t / "result.json").is_file()}
    assert 1 <= len(finished) < 4

    r = sweep(grid, out)
    assert r.returncode == 0, r.stderr[-3000:]
    summary = json.loads(r.stdout.strip().splitlines()[-1])
    assert summary["trials"] == 4 and summary["ok"] == 4 and summary["failed"] == 0
    assert summary["finished_before"] == len(finished) and summary["ran"] == 4 - len(finished)
    for name, mtime in finished.items():  # not rerun
        assert (trials / name / "result.json").stat().st_mtime_ns == mtime
    assert f"{len(finished)} finished before" in r.stderr and "[4/4]" in r.stderr  # progress

    table = rows(out)
    assert [row["trial"] for row in table] == ["p000_s1", "p000_s2", "p001_s1", "p001_s2"]
    assert [row["train.yaml:learning/lambda"] for row in table] == ["0.0", "0.0", "0.95", "0.95"]
    assert [row["seed"] for row in table] == ["1", "2", "1", "2"]
    for row in table:
        assert row["status"] == "ok" and row["train_episodes"] == str(EPISODES)
        assert row["eval_scenarios"] == "20"
        assert 0.0 <= float(row["eval_success_rate"]) <= 1.0
        rates = float(row["eval_success_rate"]) + float(row["eval_collision_rate"]) + float(row["eval_timeout_rate"])
        assert abs(rates - 1.0) < 1e-9
    # the overrides reached the trainer: the policy's recorded config has them
    for row in table:
        recorded = yaml.safe_load((trials / row["trial"] / "policy" / "config.yaml").read_text())["train"]
        assert recorded["learning"]["lambda"] == pytest.approx(float(row["train.yaml:learning/lambda"]))
        assert recorded["exploration_steps"] == 5000 and recorded["seed"] == int(row["seed"])
    assert (out / "plot.png").stat().st_size > 1000

    # a trial run again gives the same row; nothing else runs
    before = {row["trial"]: row for row in table}
    os.remove(trials / "p001_s2" / "result.json")
    r = sweep(grid, out)
    assert r.returncode == 0, r.stderr[-3000:]
    assert json.loads(r.stdout.strip().splitlines()[-1])["ran"] == 1
    assert {row["trial"]: row for row in rows(out)} == before

    # everything finished: no trial runs, Ray is not even started
    r = sweep(grid, out)
    assert r.returncode == 0 and json.loads(r.stdout.strip().splitlines()[-1])["ran"] == 0
    assert "starting Ray" not in r.stderr


@pytest.mark.parametrize("text, message", [
    ("overrides:\n  train.yaml:learning/lambada: [0.1]\n", "has no key learning/lambada"),
    ("overrides:\n  trian.yaml:learning/lambda: [0.1]\n", "there is no trian.yaml"),
    ("overrides:\n  lambda: [0.1]\n", "is not FILE.yaml:section/key"),
    ("overrides:\n  train.yaml:learning/lambda: 0.1\n", "non-empty list"),
    ("seeds: [1, -2]\n", "seeds must be"),
    ("seeds: [1, 1]\n", "a seed twice"),
    ("train_args: [--seed, 3]\n", "may not give --seed"),
    ("evaluate_args: [--scenarios, nowhere.yaml]\n", "no scenario file"),
    ("sedes: [1]\n", "unknown key"),
    ("- 1\n", "expected a map"),
])
def test_bad_grids_are_refused(tmp_path, text, message):
    grid = tmp_path / "grid.yaml"
    grid.write_text(text)
    r = sweep(grid, tmp_path / "out")
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert not (tmp_path / "out" / "ray").exists()


def test_another_grid_in_the_same_dir_is_refused(tmp_path, eval_set):
    out = tmp_path / "sweep"
    out.mkdir()
    (out / "sweep.json").write_text(json.dumps({"grid": {}, "config_dir": "/elsewhere"}) + "\n")
    grid = write_grid(tmp_path / "grid.yaml", eval_set, {"train.yaml:learning/lambda": "[0.0]"})
    r = sweep(grid, out)
    assert r.returncode == 2 and "another grid" in r.stderr


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_on_a_ray_cluster_a_failed_trial_is_reported_and_the_sweep_goes_on(tmp_path, eval_set):
    """--address: the trials run on a Ray cluster (a head started here, on the loopback address); one of them
    fails (the trainer refuses alpha 7) and the other still runs."""
    port = free_port()
    ray = os.path.join(os.path.dirname(sys.executable), "ray")
    head = subprocess.Popen([ray, "start", "--head", "--block", "--node-ip-address", "127.0.0.1", "--port", str(port),
                             "--num-cpus", "2", "--include-dashboard", "false", "--disable-usage-stats"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        grid = write_grid(tmp_path / "grid.yaml", eval_set,
                          {"train.yaml:learning/alpha": "[0.2, 7.0]", "train.yaml:exploration_steps": "[5000]"})
        grid.write_text(grid.read_text().replace("seeds: [1, 2]", "seeds: [3]"))
        out = tmp_path / "sweep"
        r = None
        for _ in range(30):  # until the head answers: a sweep that could not connect prints no summary line
            r = sweep(grid, out, "--address", f"127.0.0.1:{port}")
            if r.stdout.strip() or head.poll() is not None:
                break
            time.sleep(2)
        assert r.returncode == 1, r.stderr[-3000:]
        assert f"starting Ray at 127.0.0.1:{port}" in r.stderr
        summary = json.loads(r.stdout.strip().splitlines()[-1])
        assert summary["ok"] == 1 and summary["failed_trials"] == ["p001_s3"]
        assert "p001_s3 FAILED" in r.stderr
        table = {row["trial"]: row for row in rows(out)}
        assert table["p000_s3"]["status"] == "ok" and table["p000_s3"]["train_episodes"] == str(EPISODES)
        assert table["p001_s3"]["status"] == "failed" and "alpha" in table["p001_s3"]["error"]
    finally:  # this head only, by its process group
        if head.poll() is None:
            os.killpg(head.pid, signal.SIGTERM)
            try:
                head.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(head.pid, signal.SIGKILL)
                head.wait()
