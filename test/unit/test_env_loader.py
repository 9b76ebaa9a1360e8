"""scripts/yamabico_env_loader (robot.launch's env-loader for remote_host) sources the setup.bash of
the workspace it is installed in and runs its command there; robot.launch names it by default."""
import os
import shutil
import subprocess

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LOADER = os.path.join(ROOT, "scripts", "yamabico_env_loader")
CLEAN = {"PATH": "/usr/bin:/bin"}


def installed(tmp_path, with_setup=True):
    """A workspace laid out as colcon installs it: install/setup.bash, install/share/yamabico_rl/scripts/."""
    scripts = tmp_path / "install" / "share" / "yamabico_rl" / "scripts"
    scripts.mkdir(parents=True)
    shutil.copy(LOADER, str(scripts))
    if with_setup:
        (tmp_path / "install" / "setup.bash").write_text('export YAMABICO_TEST_WS="$(pwd)|set"\n')
    return str(scripts / "yamabico_env_loader")


def test_runs_the_command_in_the_workspace_environment(tmp_path):
    loader = installed(tmp_path)
    r = subprocess.run([loader, "bash", "-c", 'printf "%s;%s" "$YAMABICO_TEST_WS" "$1"', "arg0", "two words"],
                       env=CLEAN, cwd=str(tmp_path), capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout == "%s|set;two words" % tmp_path  # sourced, then the arguments passed unchanged


def test_the_command_status_is_passed_on(tmp_path):
    loader = installed(tmp_path)
    assert subprocess.run([loader, "sh", "-c", "exit 7"], env=CLEAN).returncode == 7


def test_no_workspace_or_no_command_is_a_clear_error(tmp_path):
    loader = installed(tmp_path, with_setup=False)
    r = subprocess.run([loader, "true"], env=CLEAN, capture_output=True, text=True)
    assert r.returncode == 1
    assert "no setup.bash" in r.stderr and "installed" in r.stderr
    r = subprocess.run([LOADER], env=CLEAN, capture_output=True, text=True)
    assert r.returncode == 2 and "usage: yamabico_env_loader COMMAND" in r.stderr


def machines(extra_env=None):
    """The <machine>s of robot.launch with remote_host set, as roslaunch resolves them (no master)."""
    code = ("import roslaunch.config, sys\n"
            "cfg = roslaunch.config.load_config_default([(sys.argv[1], ['emulate:=true', 'remote_host:=127.0.0.2',"
            " 'remote_user:=someone'])], None, verbose=False)\n"
            "for n in cfg.nodes: print('node', n.name, n.machine_name)\n"
            "for k, m in sorted(cfg.machines.items()): print('machine', k or '-', m.address, m.user, m.env_loader)\n")
    env = dict(os.environ)
    env.pop("ROS_ENV_LOADER", None)
    env.update(extra_env or {})
    r = subprocess.run(["/usr/bin/python3", "-c", code, os.path.join(ROOT, "launch", "robot.launch")],
                       env=env, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout.splitlines()


def test_robot_launch_uses_it_on_the_remote_host():
    lines = machines()
    remote = [l.split() for l in lines if l.startswith("machine workstation")]
    assert len(remote) == 1
    _, _, address, user, loader = remote[0]
    assert (address, user) == ("127.0.0.2", "someone")
    assert os.path.basename(loader) == "yamabico_env_loader" and os.access(loader, os.X_OK)
    on_remote = {l.split()[1] for l in lines if l.startswith("node") and l.split()[2] == "workstation"}
    assert on_remote == {"target_tracker", "sonar_quantizer", "q_policy"}  # the base driver stays here
    lines = machines({"ROS_ENV_LOADER": "/opt/other/env.sh"})
    assert "machine workstation 127.0.0.2 someone /opt/other/env.sh" in lines
