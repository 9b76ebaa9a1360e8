"""./yamabico bench python: control periods per second of the Gymnasium environment from Python, single and
vectorised, against the C++ loops in the same run. Progress on stderr, one JSON object last on stdout.

Figures (steps are control periods; actions uniform among the allowed ones, from a seeded generator):
  cpp_env_steps_per_s            the environment's C++ step (EnvCore) in a C++ loop: the same work, no Python
  cpp_run_episode_steps_per_s    learning::runEpisode with a random controller (the trainer's loop)
  python_raw_steps_per_s         gymnasium.make(..., observation="raw") stepped from Python (with its wrappers)
  python_paper_steps_per_s, python_image_steps_per_s    the same with the other observations
  python_raw_over_cpp            python_raw / cpp_env: the share of the C++ speed Python keeps
  sync_vector_steps_per_s        gymnasium.vector.SyncVectorEnv of --num-envs raw envs (periods of all envs)
  async_vector_steps_per_s       gymnasium.vector.AsyncVectorEnv of --workers processes
"""
import argparse
import json
import os
import sys
import time

import gymnasium
import numpy as np

import yamabico_rl.gym as yg
from yamabico_rl import _core


def log(msg):
    print(f"bench python: {msg}", file=sys.stderr, flush=True)


def allowed_actions(n, seed):
    cfg = _core.Config(yg.default_config_dir())
    allowed = np.flatnonzero(np.asarray(cfg.learn.action_mask()))
    return allowed[np.random.default_rng(seed).integers(0, len(allowed), n)]


def single(observation, seconds, actions):
    env = gymnasium.make(yg.ENV_ID, observation=observation)
    env.reset(seed=1)
    steps, n = 0, len(actions)
    t0 = time.perf_counter()
    elapsed = 0.0
    while elapsed < seconds:
        for _ in range(200):
            _, _, terminated, truncated, _ = env.step(int(actions[steps % n]))
            steps += 1
            if terminated or truncated:
                env.reset()
        elapsed = time.perf_counter() - t0
    env.close()
    return steps / elapsed, steps


def vector(kind, num_envs, seconds, actions):
    fns = [lambda: gymnasium.make(yg.ENV_ID, observation="raw") for _ in range(num_envs)]
    envs = gymnasium.vector.SyncVectorEnv(fns) if kind == "sync" else gymnasium.vector.AsyncVectorEnv(fns)
    envs.reset(seed=list(range(1, num_envs + 1)))
    batch = actions[: (len(actions) // num_envs) * num_envs].reshape(-1, num_envs)
    steps, i = 0, 0
    t0 = time.perf_counter()
    elapsed = 0.0
    while elapsed < seconds:
        for _ in range(50):
            envs.step(batch[i % len(batch)])  # ended sub-environments reset themselves (next-step autoreset)
            i += 1
            steps += num_envs
        elapsed = time.perf_counter() - t0
    envs.close()
    return steps / elapsed, steps


def main(argv=None):
    ap = argparse.ArgumentParser(prog="yamabico bench python", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seconds", type=float, default=3.0, help="per measurement (default 3)")
    ap.add_argument("--num-envs", type=int, default=4, help="environments of the vector envs (default 4)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="processes of the async vector env")
    a = ap.parse_args(argv)
    if not 0 < a.seconds <= 3600 or a.num_envs < 1 or a.workers < 1:
        ap.error("--seconds in (0, 3600], --num-envs and --workers at least 1")
    cfg = _core.Config(yg.default_config_dir())
    actions = allowed_actions(100000, 7)
    out = {}
    log("C++ environment step (EnvCore)...")
    out["cpp_env_steps_per_s"], n_cpp = _core.bench_env_core(cfg, a.seconds, 1)
    log("C++ runEpisode with a random controller...")
    out["cpp_run_episode_steps_per_s"], n_run = _core.bench_run_episode(cfg, a.seconds, 1, False)
    measured = n_cpp + n_run
    for obs in ("raw", "paper", "image"):
        log(f"Python, one env, observation={obs}...")
        out[f"python_{obs}_steps_per_s"], n = single(obs, a.seconds, actions)
        measured += n
    log("C++ environment step again (the machine's load drifts)...")
    again, n = _core.bench_env_core(cfg, a.seconds, 2)
    measured += n
    out["cpp_env_steps_per_s"] = (out["cpp_env_steps_per_s"] + again) / 2
    log(f"SyncVectorEnv of {a.num_envs}...")
    out["sync_vector_steps_per_s"], n = vector("sync", a.num_envs, a.seconds, actions)
    measured += n
    log(f"AsyncVectorEnv of {a.workers} processes...")
    out["async_vector_steps_per_s"], n = vector("async", a.workers, a.seconds, actions)
    measured += n
    out = {k: round(v) for k, v in out.items()}
    out["python_raw_over_cpp"] = round(out["python_raw_steps_per_s"] / out["cpp_env_steps_per_s"], 3)
    out["cpp_over_python_raw"] = round(out["cpp_env_steps_per_s"] / out["python_raw_steps_per_s"], 3)
    out.update({"num_envs": a.num_envs, "workers": a.workers, "cores": os.cpu_count(),
                "seconds_each": a.seconds, "steps_measured": measured})
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
