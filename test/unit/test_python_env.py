"""The Gymnasium environment and the module under it (python/yamabico_rl/gym.py, src/python/).

Run in the venv of ./yamabico python (cmake/python.cmake registers it with ctest): Gymnasium's own checker
on the three observation modes, the step-by-step equivalence with the C++ runEpisode, the scenario stream
against the C++ trainer's, and bad arguments raising Python exceptions.
"""
import csv
import math
import os
import subprocess
import sys
import tempfile

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import yamabico_rl.gym as yg
from yamabico_rl import _core

ENV = "yamabico_rl/YamabicoReach-v0"


def make(**kw):
    return gymnasium.make(ENV, **kw)


# --- the contract --------------------------------------------------------------------------------------

@pytest.mark.parametrize("observation", ["paper", "raw", "image"])
def test_check_env(observation):
    env = make(observation=observation)
    check_env(env.unwrapped, skip_render_check=True)
    for mode in ("rgb_array", "top_view"):
        check_env(make(observation=observation, render_mode=mode).unwrapped)


def test_spaces():
    assert make(observation="paper").observation_space == gymnasium.spaces.Discrete(2464)
    raw = make(observation="raw").observation_space
    assert isinstance(raw, gymnasium.spaces.Box) and raw.shape == (12,) and raw.dtype == np.float32
    assert float(raw.high[0]) == 2.5 and float(raw.high[7]) == 1.0
    image = make(observation="image").observation_space
    assert set(image.spaces) == {"raw", "image"}
    assert image["image"].shape == (120, 160, 3) and image["image"].dtype == np.uint8
    assert make().action_space == gymnasium.spaces.Discrete(9)


def test_info_and_mask():
    env = make(observation="raw")
    obs, info = env.reset(seed=2)
    # the shipped train.yaml: reverse_actions false masks Bw/Bw (0), Bw/St (1) and St/Bw (3)
    assert info["action_mask"].dtype == np.int8
    assert info["action_mask"].tolist() == [0, 0, 1, 0, 1, 1, 1, 1, 1]
    assert info["outcome"] == "running" and info["steps"] == 0
    assert 0 <= info["state"] < 2464 and info["state"] == info["vision_state"] * 224 + info["sonar_state"]
    obs, reward, terminated, truncated, info = env.step(8)
    assert info["steps"] == 1 and info["periods"] == 1
    assert obs.shape == (12,) and np.all(obs[:7] >= 0) and np.all(obs[:7] <= 2.5)


def test_episode_ends_as_the_trainer_says():
    env = make(observation="paper")
    outcomes = {}
    for seed in range(6):
        env.reset(seed=seed)
        total = 0.0
        while True:
            _, reward, terminated, truncated, info = env.step(8)  # straight ahead
            total += reward
            if terminated or truncated:
                break
        outcomes[info["outcome"]] = outcomes.get(info["outcome"], 0) + 1
        assert info["outcome"] in ("success", "collision", "timeout")
        assert total == (1.0 if info["outcome"] == "success" else 0.0)
        assert truncated == (info["outcome"] == "timeout")
        if info["outcome"] != "timeout":
            assert terminated
        with pytest.raises(RuntimeError, match="reset"):
            env.unwrapped.step(8)
    assert "collision" in outcomes or "success" in outcomes


def test_timeout_is_terminal_as_train_yaml_says():
    env = make(observation="paper")
    env.reset(seed=1)
    while True:
        _, _, terminated, truncated, info = env.step(4)  # St/St: the robot never moves
        if terminated or truncated:
            break
    assert info["outcome"] == "timeout" and truncated
    assert terminated == env.unwrapped.config.learn.timeout_terminal
    assert info["steps"] == env.unwrapped.config.max_steps


def test_reset_seed_is_reproducible_and_the_stream_goes_on():
    env = make(observation="raw")
    a, _ = env.reset(seed=11)
    first = env.unwrapped.scenario
    second_obs, _ = env.reset()
    second = env.unwrapped.scenario
    b, _ = env.reset(seed=11)
    assert np.array_equal(a, b) and env.unwrapped.scenario == first
    assert second != first
    cfg = env.unwrapped.config
    assert first == _core.trainer_scenario(cfg, 11, 0) and second == _core.trainer_scenario(cfg, 11, 1)


def test_scenarios_file_and_options(tmp_path):
    path = tmp_path / "two.yaml"
    path.write_text("- robot: [0.5, 0.5, 0.785]\n  target: [2.3, 2.4]\n"
                    "  obstacle: {shape: box, x: 1.5, y: 1.5, size: [0.3, 0.4], theta: 0.2}\n"
                    "- robot: [0.6, 2.0, 0.0]\n  target: [2.4, 1.0]\n"
                    "  obstacle: {shape: cylinder, x: 1.4, y: 1.5, diameter: 0.3}\n")
    env = make(observation="paper", scenarios=str(path))
    env.reset(seed=5)
    assert env.unwrapped.scenario.robot == (0.5, 0.5, 0.785)
    env.reset()
    assert env.unwrapped.scenario.robot == (0.6, 2.0, 0.0)
    env.reset()
    assert env.unwrapped.scenario.robot == (0.5, 0.5, 0.785)
    env.reset(options={"index": 1})
    assert env.unwrapped.scenario.target == (2.4, 1.0)
    env.reset(options={"scenario": {"robot": [1.0, 1.0, 0.0], "target": [2.0, 2.0]}})
    assert env.unwrapped.scenario.obstacle == {"shape": "none"}


def test_render_modes():
    env = make(observation="raw", render_mode="rgb_array")
    env.reset(seed=3)
    img = env.render()
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    top = make(observation="raw", render_mode="top_view", top_view_size=200)
    top.reset(seed=3)
    view = top.render()
    assert view.shape == (200, 200, 3)
    # the target is drawn yellow: some pixel is strongly yellow
    assert np.any((view[..., 0] > 200) & (view[..., 1] > 180) & (view[..., 2] < 80))
    image_env = make(observation="image")
    obs, _ = image_env.reset(seed=3)
    assert np.array_equal(obs["image"], img)  # the observation's image is the camera's


def test_raw_is_what_the_perception_sees():
    env = make(observation="raw")
    obs, info = env.reset(seed=4)
    details = env.unwrapped.observation_details()
    assert np.allclose(obs[:7], details["front_ranges"], atol=1e-6)
    det = details["detection"]
    assert obs[7] == (1.0 if det["visible"] else 0.0)
    assert math.isclose(obs[10], det["size_measure"], rel_tol=1e-6, abs_tol=1e-7)
    # the same perception from the image and the ranges, as the ROS path feeds it
    cfg = env.unwrapped.config
    p = _core.Perception(cfg)
    again = p.observe_image(env.unwrapped.camera_image(), details["ranges"])
    assert again["state"] == info["state"]


def test_vector_env():
    envs = gymnasium.make_vec(ENV, num_envs=3, vectorization_mode="sync", observation="raw")
    obs, info = envs.reset(seed=[1, 2, 3])
    assert obs.shape == (3, 12)
    for _ in range(50):
        obs, reward, terminated, truncated, info = envs.step(np.array([8, 7, 5]))
    assert obs.shape == (3, 12) and reward.shape == (3,)
    envs.close()


# --- the same trajectory as the C++ loop ---------------------------------------------------------------

def scripted(seed, n):
    rng = np.random.default_rng(seed)
    allowed = [2, 4, 5, 6, 7, 8]
    return [int(allowed[i]) for i in rng.choice(len(allowed), n, p=[0.1, 0.05, 0.15, 0.1, 0.2, 0.4])]


@pytest.mark.parametrize("decisions", [False, True])
def test_same_trajectory_as_run_episode(decisions):
    env = make(observation="paper", decisions=decisions).unwrapped
    cfg = env.config
    compared = 0
    for seed in range(8):
        actions = scripted(100 + seed, 400)
        state, info = env.reset(seed=seed)
        cpp = _core.run_episode(cfg, env.scenario, actions, decisions,
                                _core.stream_seed(seed, 0, _core.STREAM_NOISE))
        states, poses, rewards, periods = [], [], [], []
        for a in actions:
            states.append(state)
            poses.append(list(env._core.pose()))
            state, reward, terminated, truncated, info = env.step(a)
            rewards.append(reward)
            periods.append(info["periods"])
            if terminated or truncated:
                break
        assert states == cpp["states"], f"seed {seed}"
        assert poses == cpp["poses"], f"seed {seed}"  # exactly: the same code on the same numbers
        assert rewards == cpp["rewards"] and periods == cpp["periods"]
        assert info["outcome"] == cpp["outcome"] and info["steps"] == cpp["steps"]
        assert cpp["actions"] == actions[:len(states)]
        compared += sum(periods)
    assert compared > 300  # control periods compared


def test_scenario_stream_is_the_trainers(tmp_path):
    """The start distances of the C++ trainer's first episodes are those of reset(seed=S)'s scenarios."""
    tools = yg.tools_dir()
    out = tmp_path / "policy"
    cfg_dir = tmp_path / "config"
    # a short exploration: the stream of scenarios does not depend on it
    subprocess.run(["cp", "-r", yg.default_config_dir(), str(cfg_dir)], check=True)
    train_yaml = (cfg_dir / "train.yaml").read_text().replace("exploration_steps: 60000", "exploration_steps: 3000")
    (cfg_dir / "train.yaml").write_text(train_yaml)
    r = subprocess.run([os.path.join(tools, "yamabico_train"), "--seed", "7", "--max-episodes", "25", "--out", str(out),
                        "--config-dir", str(cfg_dir)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    assert r.returncode in (0, 3), r.stderr  # 3: the target success rate was not reached
    with open(out / "learning_curve.csv") as f:
        distances = [float(r["start_distance"]) for r in csv.DictReader(f)]
    assert len(distances) == 25
    env = make(observation="paper", config_dir=str(cfg_dir)).unwrapped
    env.reset(seed=7)
    for e, d in enumerate(distances):
        if e:
            env.reset()
        s = env.scenario
        assert math.isclose(math.hypot(s.target[0] - s.robot[0], s.target[1] - s.robot[1]), d, abs_tol=5.01e-4), e  # 4 significant digits in the CSV


# --- bad arguments: Python exceptions, never a crash ---------------------------------------------------

def test_bad_arguments():
    with pytest.raises(ValueError, match="observation must be one of"):
        make(observation="pixels")
    with pytest.raises(ValueError, match="render_mode"):
        make(render_mode="ansi")
    with pytest.raises(ValueError, match="render_mode"):
        yg.YamabicoReachEnv(render_mode="human")
    with pytest.raises(FileNotFoundError):
        make(config_dir="/nonexistent/config")
    env = make(observation="raw")
    env.reset(seed=1)
    for bad in (9, -1, 2.5, "8", None, np.array([1, 2]), True):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    env.step(np.int64(8))  # numpy integers are actions
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-3)
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"scenaro": {}})
    with pytest.raises(ValueError, match="needs scenarios"):
        env.reset(options={"index": 0})
    with pytest.raises(ValueError):  # a scenario that leaves the field
        env.reset(options={"scenario": {"robot": [5.0, 1.0, 0.0], "target": [2.0, 2.0]}})
    with pytest.raises(ValueError, match="shape"):
        env.reset(options={"scenario": {"robot": [1.0, 1.0, 0.0], "target": [2.0, 2.0], "obstacle": {"shape": "cone"}}})
    with pytest.raises(gymnasium.error.ResetNeeded):
        make().step(8)


def test_bad_scenario_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("- robot: [0.5, 0.5, 0.0]\n  target: [2.3, 2.4]\n- robot: [0.5, 0.5]\n  target: [2.0, 2.0]\n")
    with pytest.raises(_core.ScenarioError, match=r"bad\.yaml.*scenario 1"):
        make(scenarios=str(bad))
    overlapping = tmp_path / "overlap.yaml"
    overlapping.write_text("- robot: [1.0, 1.0, 0.0]\n  target: [1.1, 1.0]\n")
    with pytest.raises(ValueError):
        make(scenarios=str(overlapping))
    with pytest.raises(ValueError):
        make(scenarios=str(tmp_path / "missing.yaml"))
    empty = tmp_path / "empty.yaml"
    empty.write_text("[]\n")
    with pytest.raises(ValueError):
        make(scenarios=str(empty))


def test_module_refuses_misuse():
    cfg = _core.Config(yg.default_config_dir())
    world = _core.World(cfg)
    with pytest.raises(RuntimeError, match="reset"):
        world.step(1, 1)
    with pytest.raises(RuntimeError, match="reset"):
        world.render()
    world.reset(_core.trainer_scenario(cfg, 1, 0))
    with pytest.raises(ValueError, match="wheel levels"):
        world.step(2, 0)
    assert world.step(1, 1)[0] in ("running", "success", "collision", "timeout")
    p = _core.Perception(cfg)
    with pytest.raises(ValueError, match="uint8"):
        p.observe_image(np.zeros((10, 10), dtype=np.uint8), [1.0] * 12)
    with pytest.raises(ValueError, match="uint8"):
        p.observe_image(np.zeros((10, 10, 3), dtype=np.float32), [1.0] * 12)
    with pytest.raises(ValueError, match="sonar ranges"):
        p.observe_image(np.zeros((10, 10, 3), dtype=np.uint8), [1.0] * 3)
    with pytest.raises(ValueError, match="encoding"):
        p.observe_image(np.zeros((10, 10, 3), dtype=np.uint8), [1.0] * 12, encoding="yuv")
    with pytest.raises(IndexError):
        _core.action_levels(9)
    with pytest.raises(IndexError):
        _core.decision_holds(cfg.learn, cfg, 2464, 0, 1)
    with pytest.raises(RuntimeError, match="reset"):
        _core.EnvCore(cfg).step(8)
    with pytest.raises(IndexError, match="outside 0..8"):
        _core.EnvCore(cfg).step(11)
    with pytest.raises(ValueError):
        _core.run_episode(cfg, _core.trainer_scenario(cfg, 1, 0), [], False)
    with pytest.raises(_core.MapError):
        _core.Config(yg.default_config_dir(), map="/nonexistent.map")
    with tempfile.TemporaryDirectory() as d:
        subprocess.run(["cp", "-r", yg.default_config_dir() + "/.", d], check=True)
        with open(os.path.join(d, "sim.yaml"), "a") as f:
            f.write("max_stepz: 3\n")
        with pytest.raises(_core.ConfigError, match="max_stepz"):
            _core.Config(d)


def test_a_crash_would_show():
    """The misuse above in a fresh interpreter: it ends normally (a segfault would be -11)."""
    code = ("import numpy as np, yamabico_rl.gym as yg\nfrom yamabico_rl import _core\n"
            "cfg = _core.Config(yg.default_config_dir())\n"
            "for f in (lambda: _core.World(cfg).pose(), lambda: _core.World(cfg).top_view(),\n"
            "          lambda: _core.EnvCore(cfg).image(), lambda: _core.EnvCore(cfg).top_view(),\n"
            "          lambda: _core.EnvCore(cfg).observation(), lambda: _core.Perception(cfg).observe(_core.World(cfg))):\n"
            "    try:\n        f()\n    except RuntimeError:\n        pass\n"
            "print('survived')\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0 and "survived" in r.stdout, r.stderr
