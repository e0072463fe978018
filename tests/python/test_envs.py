"""The Gymnasium environments of eelswimmer.envs: registration, Gymnasium's checker,
the episode's start from the saved steady swim, the observations and rewards against
the FMU's outputs, set-points and waypoints, determinism, bad actions, vector
environments in this process and in spawned ones, and the renderer."""
import functools
import math
import os
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import eelswimmer
from eelswimmer.envs import DepthHeadingEnv, HeadingEnv, WaypointsEnv, wrap_angle
from eelswimmer.envs.render import body_curve

IDS = {"EelSwimmer/Heading-v0": HeadingEnv, "EelSwimmer/Waypoints-v0": WaypointsEnv,
       "EelSwimmer/DepthHeading-v0": DepthHeadingEnv}
H = 0.05  # s, the default control step


@pytest.fixture
def make(fmu_path):
    """gymnasium.make on the test's FMU; every env made is closed at the end."""
    made = []

    def _make(env_id, **kwargs):
        env = gymnasium.make(env_id, fmu=fmu_path, **kwargs)
        made.append(env)
        return env

    yield _make
    for env in made:
        env.close()


def run(env, actions, seed=None, options=None):
    """(observations, rewards, infos, terminated, truncated) of reset then the actions."""
    obs, info = env.reset(seed=seed, options=options)
    observations, rewards, infos = [obs], [], [info]
    terminated = truncated = False
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(np.asarray(a, dtype=np.float32))
        observations.append(obs)
        rewards.append(reward)
        infos.append(info)
        if terminated or truncated:
            break
    return np.array(observations), np.array(rewards), infos, terminated, truncated


def random_actions(space, n, seed=0):
    rng = np.random.default_rng(seed)
    return rng.uniform(space.low, space.high, size=(n, *space.shape)).astype(np.float32)


# ---------------------------------------------------------------- registration and API


@pytest.mark.parametrize("env_id", IDS)
def test_import_registers_the_ids_and_the_spaces_are_float32_boxes(make, env_id):
    env = make(env_id)
    assert type(env.unwrapped) is IDS[env_id]
    assert env.observation_space.dtype == np.float32 and env.action_space.dtype == np.float32
    n_obs = {"EelSwimmer/Heading-v0": 5, "EelSwimmer/Waypoints-v0": 6, "EelSwimmer/DepthHeading-v0": 9}
    n_act = {"EelSwimmer/Heading-v0": 1, "EelSwimmer/Waypoints-v0": 1, "EelSwimmer/DepthHeading-v0": 2}
    assert env.observation_space.shape == (n_obs[env_id],)
    assert env.action_space.shape == (n_act[env_id],)
    assert np.all(env.action_space.low == -1.0) and np.all(env.action_space.high == 1.0)


def test_the_package_imports_without_gymnasium():
    # sys.modules[name] = None makes `import name` raise ImportError, as if not installed.
    code = ("import sys; sys.modules['gymnasium'] = None\n"
            "import eelswimmer\n"
            "assert eelswimmer.Swimmer and eelswimmer.find_fmu\n"
            "try:\n    import eelswimmer.envs\nexcept ImportError:\n    print('no envs')\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "no envs"


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_check_env_passes_without_a_warning(make, env_id):
    env = make(env_id)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    assert [str(w.message) for w in caught] == []


def test_check_env_with_the_frequency_action_warns_only_that_its_box_is_not_normalised(make):
    env = make("EelSwimmer/Heading-v0", frequency_action=True)
    assert env.action_space.low.tolist() == [-1.0, np.float32(0.8)]
    assert env.action_space.high.tolist() == [1.0, 2.0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    messages = [str(w.message) for w in caught]
    assert len(messages) == 1 and "symmetric and normalized" in messages[0], messages


def test_wrap_angle_is_on_minus_pi_exclusive_to_pi_inclusive():
    assert wrap_angle(math.pi) == math.pi
    assert wrap_angle(-math.pi) == math.pi
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(0.25) == 0.25
    assert wrap_angle(-0.25 + 10 * math.pi) == pytest.approx(-0.25)
    values = np.random.default_rng(1).uniform(-50, 50, 2000)
    wrapped = np.array([wrap_angle(v) for v in values])
    assert np.all((wrapped > -math.pi) & (wrapped <= math.pi))
    assert np.allclose(np.cos(wrapped), np.cos(values)) and np.allclose(np.sin(wrapped), np.sin(values))


# ---------------------------------------------------------------- the episode's start


def test_every_reset_restores_the_saved_steady_swim_without_stepping_the_fmu(make, fmu_path):
    env = make("EelSwimmer/Heading-v0")
    u = env.unwrapped
    first, info0 = env.reset(seed=0)
    # The saved state is 8 beats (6 s) of straight swimming from initial.speed = 0.75.
    with eelswimmer.Swimmer({"initial.speed": 0.75}, fmu=fmu_path) as s:
        s.advance_to(6.0)
        rate, speed, phase, heading = s.get(["head.yaw_rate", "head.forward_speed", "state.phase",
                                             "head.heading"])
    expected = np.array([0.0, rate, speed, math.sin(phase), math.cos(phase)], dtype=np.float32)
    assert first.tobytes() == expected.tobytes()
    assert info0["heading"] == heading and info0["setpoint"] == heading
    assert (info0["time"], info0["x"], info0["y"], info0["actuation_energy"]) == (0.0, 0.0, 0.0, 0.0)
    run(env, [[0.8]] * 30)
    steps = []
    original = u._slave.fmi2DoStep
    u._slave.fmi2DoStep = lambda *args: steps.append(args) or original(*args)
    try:
        again, info = env.reset(seed=0)
    finally:
        u._slave.fmi2DoStep = original
    assert steps == [], "reset must restore the saved state, not simulate"
    assert again.tobytes() == first.tobytes() and info == info0
    assert u._swimmer.time == 6.0, "the FMU's time restarts from the saved time"


def test_info_reports_time_since_the_start_and_positions_from_the_start(make):
    env = make("EelSwimmer/Heading-v0")
    _, _, infos, _, _ = run(env, [[0.0]] * 40, seed=0)
    assert [i["time"] for i in infos] == pytest.approx([k * H for k in range(41)])
    # Straight at about 0.78 m/s along the x axis for 2 s.
    assert 1.4 < infos[-1]["x"] < 1.7 and abs(infos[-1]["y"]) < 0.15
    energy = [i["actuation_energy"] for i in infos]
    assert energy[0] == 0.0 and all(b > a for a, b in zip(energy, energy[1:]))


# ---------------------------------------------------------------- Heading-v0


def test_heading_observation_and_reward_are_those_of_the_fmu_outputs(make):
    env = make("EelSwimmer/Heading-v0", energy_weight=0.5)
    u = env.unwrapped
    env.reset(options={"setpoints": [(0.0, 0.0), (0.5, 1.0)]})
    previous_energy = 0.0
    for k in range(20):
        obs, reward, _, _, info = env.step(np.array([-0.6], dtype=np.float32))
        rate, speed, phase, heading = u._swimmer.get(["head.yaw_rate", "head.forward_speed",
                                                      "state.phase", "head.heading"])
        setpoint = 0.0 if info["time"] < 0.5 - 1e-9 else 1.0
        error = wrap_angle(setpoint - heading)
        assert info["setpoint"] == setpoint and info["heading"] == heading
        assert obs.tolist() == np.array([error, rate, speed, math.sin(phase), math.cos(phase)],
                                        dtype=np.float32).tolist()
        spent = info["actuation_energy"] - previous_energy
        previous_energy = info["actuation_energy"]
        assert spent > 0
        assert reward == pytest.approx(-error * error * H - 0.5 * spent, rel=1e-12, abs=1e-15)


def test_a_positive_turn_curvature_turns_clockwise_and_the_error_grows(make):
    env = make("EelSwimmer/Heading-v0")
    obs_r, _, infos_r, _, _ = run(env, [[1.0]] * 40, options={"setpoints": [(0.0, 0.0)]})
    obs_l, _, infos_l, _, _ = run(env, [[-1.0]] * 40, options={"setpoints": [(0.0, 0.0)]})
    assert infos_r[-1]["heading"] < infos_r[0]["heading"] - 0.8
    assert infos_l[-1]["heading"] > infos_l[0]["heading"] + 0.8
    assert obs_r[-1][0] > 0.8 and obs_l[-1][0] < -0.8, "error = set-point minus heading"
    assert infos_r[-1]["turn"] == 1.0


def test_default_setpoints_change_every_5_to_8_s_within_90_degrees_of_the_start(make):
    env = make("EelSwimmer/Heading-v0", episode_seconds=40.0)
    schedules = []
    for seed in (1, 2):
        _, _, infos, _, truncated = run(env, [[0.0]] * 800, seed=seed)
        assert truncated and infos[-1]["time"] == pytest.approx(40.0)
        start = infos[0]["heading"]
        setpoints = [i["setpoint"] for i in infos]
        changes = [i["time"] for a, i in zip(infos, infos[1:]) if i["setpoint"] != a["setpoint"]]
        assert setpoints[0] == start
        assert 4 <= len(changes) <= 8
        gaps = np.diff([0.0, *changes])
        assert np.all(gaps >= 5.0 - 1e-6) and np.all(gaps <= 8.0 + H + 1e-6), gaps
        assert all(abs(s - start) <= math.pi / 2 for s in setpoints)
        schedules.append(env.unwrapped.setpoints.entries)
    assert schedules[0] != schedules[1], "the seed draws the set-points"


def test_the_setpoints_option_gives_every_controller_the_same_sequence(make):
    """A proportional steer on the observed error earns more than swimming straight on
    the same sequence, and less than on an easier one: the option fixes the sequence."""
    env = make("EelSwimmer/Heading-v0", episode_seconds=12.0)
    sequence = {"setpoints": [(0.0, 0.0), (2.0, 1.2), (7.0, -0.6)]}

    def episode_return(policy, options, seed):
        obs, _ = env.reset(seed=seed, options=options)
        total, done = 0.0, False
        while not done:
            obs, reward, terminated, truncated, info = env.step(policy(obs))
            total += reward
            done = terminated or truncated
        return total, env.unwrapped.setpoints.entries

    steer = lambda obs: np.array([np.clip(-2.0 * obs[0], -1, 1)], dtype=np.float32)  # noqa: E731
    straight = lambda obs: np.zeros(1, dtype=np.float32)  # noqa: E731
    steered, entries_a = episode_return(steer, sequence, seed=1)
    held, entries_b = episode_return(straight, sequence, seed=2)
    assert entries_a == entries_b == sequence["setpoints"]
    assert steered > held + 1.0
    easy, _ = episode_return(steer, {"setpoints": [(0.0, 0.0)]}, seed=3)
    assert easy > steered


def test_reset_refuses_unknown_options_and_bad_setpoints_naming_them(make):
    env = make("EelSwimmer/Heading-v0")
    with pytest.raises(ValueError, match="setpoint"):
        env.reset(options={"setpoint": [(0.0, 1.0)]})
    with pytest.raises(ValueError, match="not ascending"):
        env.reset(options={"setpoints": [(0.0, 0.0), (5.0, 1.0), (2.0, 0.5)]})
    with pytest.raises(ValueError, match="not 2 finite numbers"):
        env.reset(options={"setpoints": [(0.0, math.nan)]})
    with pytest.raises(ValueError, match="waypoints"):
        make("EelSwimmer/Waypoints-v0").reset(options={"waypoints": []})


def test_the_episode_is_truncated_at_episode_seconds_and_then_needs_a_reset(make):
    env = make("EelSwimmer/Heading-v0", episode_seconds=1.0)
    _, rewards, infos, terminated, truncated = run(env, [[0.0]] * 100, seed=0)
    assert len(rewards) == 20 and truncated and not terminated
    assert infos[-1]["time"] == pytest.approx(1.0)
    with pytest.raises(RuntimeError, match="reset"):
        env.unwrapped.step(np.zeros(1, dtype=np.float32))


def test_the_frequency_action_sets_the_beat_within_its_bounds(make):
    env = make("EelSwimmer/Heading-v0", frequency_action=True)
    fast = run(env, [[0.0, 2.0]] * 60, seed=0)
    slow = run(env, [[0.0, 0.8]] * 60, seed=0)
    clipped = run(env, [[0.0, 3.5]] * 60, seed=0)
    assert fast[2][-1]["frequency"] == 2.0 and clipped[2][-1]["frequency"] == 2.0
    assert fast[0][-1][2] > slow[0][-1][2] + 0.2, "a faster beat swims faster"
    assert fast[0].tobytes() == clipped[0].tobytes()
    assert env.unwrapped._swimmer["gait.frequency"] == 2.0


# ---------------------------------------------------------------- actions out of bounds


@pytest.mark.parametrize("env_id", ["EelSwimmer/Heading-v0", "EelSwimmer/DepthHeading-v0"])
def test_out_of_bounds_actions_are_clipped_to_the_box(make, env_id):
    env = make(env_id)
    n = env.action_space.shape[0]
    big = run(env, [[5.0, -7.0][:n]] * 15, seed=0)
    edge = run(env, [[1.0, -1.0][:n]] * 15, seed=0)
    assert big[0].tobytes() == edge[0].tobytes() and big[1].tolist() == edge[1].tolist()
    assert big[2][-1]["turn"] == 1.0
    if n == 2:
        assert big[2][-1]["dive"] == -1.0


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_non_finite_action_is_refused_and_never_reaches_the_fmu(make, env_id, bad):
    env = make(env_id)
    u = env.unwrapped
    n = env.action_space.shape[0]
    env.reset(seed=0)
    env.step(np.full(n, 0.3, dtype=np.float32))
    before = u._swimmer.continuous_state()
    calls = []
    original_set, original_step = u._slave.fmi2SetReal, u._slave.fmi2DoStep
    u._slave.fmi2SetReal = lambda *a: calls.append("set") or original_set(*a)
    u._slave.fmi2DoStep = lambda *a: calls.append("step") or original_step(*a)
    try:
        action = np.full(n, 0.3, dtype=np.float32)
        action[-1] = bad
        with pytest.raises(ValueError, match=r"action .*(nan|inf).* not finite"):
            env.step(action)
    finally:
        u._slave.fmi2SetReal, u._slave.fmi2DoStep = original_set, original_step
    assert calls == []
    assert u._swimmer.continuous_state().tobytes() == before.tobytes()
    env.step(np.full(n, 0.3, dtype=np.float32))  # the episode goes on


def test_an_action_of_the_wrong_shape_is_refused(make):
    env = make("EelSwimmer/DepthHeading-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(1, dtype=np.float32))


# ---------------------------------------------------------------- determinism


@pytest.mark.parametrize("env_id", IDS)
def test_the_same_seed_and_actions_give_bit_identical_episodes_in_two_instances(make, env_id):
    a, b = make(env_id), make(env_id)
    actions = random_actions(a.action_space, 170, seed=5)  # past the first set-point change (5 to 8 s)
    first = run(a, actions, seed=11)
    second = run(b, actions, seed=11)
    replay = run(a, actions, seed=11)
    for other in (second, replay):
        assert first[0].tobytes() == other[0].tobytes()
        assert first[1].tobytes() == other[1].tobytes()
        assert first[2] == other[2]
    different = run(b, actions, seed=12)
    assert first[0].tobytes() != different[0].tobytes(), "another seed, other set-points"


# ---------------------------------------------------------------- Waypoints-v0


def test_waypoints_reward_progress_a_bonus_on_reaching_and_terminate_after_the_last(make):
    env = make("EelSwimmer/Waypoints-v0", energy_weight=0.0, reach_bonus=5.0)
    waypoints = [[1.5, 0.0], [3.0, 0.0]]
    obs, rewards, infos, terminated, truncated = run(env, [[0.0]] * 200, options={"waypoints": waypoints})
    assert terminated and not truncated
    assert [i["reached"] for i in infos][-1] == 2
    switch = next(k for k, i in enumerate(infos) if i["waypoint"] == 1)
    assert infos[switch - 1]["distance"] > 0.5
    bonus_steps = [k for k, r in enumerate(rewards, start=1) if r > 1.0]
    assert bonus_steps == [switch, len(rewards)]
    # The reaching step's progress is toward the waypoint reached, then the next is shown.
    x, y = infos[switch]["x"], infos[switch]["y"]
    progress = infos[switch - 1]["distance"] - math.hypot(x - 1.5, y)
    assert rewards[switch - 1] == pytest.approx(5.0 + progress, abs=1e-9)
    assert infos[switch]["distance"] == pytest.approx(math.hypot(x - 3.0, y))
    for k in range(1, len(infos)):
        if k in bonus_steps:
            continue
        progress = infos[k - 1]["distance"] - infos[k]["distance"]
        assert rewards[k - 1] == pytest.approx(progress, abs=1e-12)
        assert obs[k][1] == np.float32(infos[k]["distance"])
    assert infos[-1]["distance"] <= 0.5
    x, y = infos[-1]["x"], infos[-1]["y"]
    assert math.hypot(x - 3.0, y) == pytest.approx(infos[-1]["distance"])


def test_a_proportional_steer_on_the_bearing_error_reaches_random_waypoints(make):
    env = make("EelSwimmer/Waypoints-v0")
    for seed in (3, 4):
        obs, info = env.reset(seed=seed)
        assert info["setpoint"] == pytest.approx(math.atan2(*reversed(env.unwrapped.waypoints[0])))
        terminated = truncated = False
        while not (terminated or truncated):
            turn = np.clip(-2.0 * obs[0], -1.0, 1.0)  # bearing error > 0: the point is to the left
            obs, _, terminated, truncated, info = env.step(np.array([turn], dtype=np.float32))
        assert terminated and info["reached"] == 3, (seed, info)


# ---------------------------------------------------------------- DepthHeading-v0


def test_depth_heading_observation_reward_and_dive_sign(make):
    env = make("EelSwimmer/DepthHeading-v0", depth_weight=2.0, energy_weight=0.0)
    u = env.unwrapped
    env.reset(options={"setpoints": [(0.0, 0.0, 0.0), (1.0, 0.5, -0.4)]})
    for k in range(40):
        obs, reward, _, _, info = env.step(np.array([0.2, 0.4], dtype=np.float32))
        z, rate, pitch, pitch_rate, roll, speed, phase, heading = u._swimmer.get(
            ["head.z", "head.yaw_rate", "head.pitch", "head.pitch_rate", "head.roll",
             "head.forward_speed", "state.phase", "head.heading"])
        heading_sp, depth_sp = (0.0, 0.0) if info["time"] < 1.0 - 1e-9 else (0.5, -0.4)
        e, d = wrap_angle(heading_sp - heading), depth_sp - z
        expected = [e, d, rate, pitch, pitch_rate, wrap_angle(roll), speed, math.sin(phase), math.cos(phase)]
        assert obs.tolist() == np.array(expected, dtype=np.float32).tolist()
        assert (info["setpoint"], info["depth_setpoint"]) == (heading_sp, depth_sp)
        assert reward == pytest.approx(-(e * e + 2.0 * d * d) * H, rel=1e-12)
    assert info["z"] < -0.1 and info["pitch"] < 0, "a positive dive curvature dives, nose down"
    assert info["dive"] == np.float32(0.4)


def test_a_hard_dive_rolls_the_body_over_and_the_observed_roll_stays_wrapped(make):
    env = make("EelSwimmer/DepthHeading-v0")
    obs, _, infos, _, _ = run(env, [[0.0, 1.0]] * 120, seed=0)
    rolls = np.array([i["roll"] for i in infos])
    assert rolls.min() < -math.pi, "the FMU's roll is unwrapped: the dive rolled the body over"
    assert obs.tolist() == np.array([obs[k].tolist()[:5] + [wrap_angle(r)] + obs[k].tolist()[6:]
                                     for k, r in enumerate(rolls)], dtype=np.float32).tolist()
    assert np.all(obs[:, 5] > -math.pi) and np.all(obs[:, 5] <= np.float32(math.pi))
    assert all(o in env.observation_space for o in obs)


def test_depth_heading_default_setpoints_change_in_depth_too(make):
    env = make("EelSwimmer/DepthHeading-v0", episode_seconds=30.0)
    _, _, infos, _, _ = run(env, [[0.0, 0.0]] * 600, seed=9)
    depths = {i["depth_setpoint"] for i in infos}
    headings = {i["setpoint"] for i in infos}
    assert infos[0]["depth_setpoint"] == 0.0 and len(depths) >= 4 and len(headings) >= 4
    assert all(abs(z) <= 0.75 for z in depths)


# ---------------------------------------------------------------- vector environments


def test_sync_vector_env_steps_each_sub_env_as_a_single_env_would(fmu_path, make):
    envs = gymnasium.make_vec("EelSwimmer/Heading-v0", num_envs=2, vectorization_mode="sync", fmu=fmu_path)
    try:
        actions = random_actions(envs.single_action_space, 30, seed=2)
        obs, _ = envs.reset(seed=[21, 22])
        vector_obs = [obs]
        for a in actions:
            obs, *_ = envs.step(np.stack([a, -a]))
            vector_obs.append(obs)
        vector_obs = np.array(vector_obs)
    finally:
        envs.close()
    single = make("EelSwimmer/Heading-v0")
    for k, (seed, sign) in enumerate(((21, 1), (22, -1))):
        alone = run(single, sign * actions, seed=seed)[0]
        assert vector_obs[:, k].tobytes() == alone.tobytes()


def _make_heading(fmu):
    # Module-level, so the spawned processes unpickle it by reference (importing this
    # module, and with it eelswimmer, which registers the ids).
    return gymnasium.make("EelSwimmer/Heading-v0", fmu=fmu)


def test_async_vector_env_in_spawned_processes_gets_the_fmu_path_and_matches_sync(fmu_path, monkeypatch,
                                                                               tmp_path):
    # Neither $EELSWIMMER_FMU nor a target/ folder above the working directory: the
    # processes can only know the FMU from the keyword.
    fmu = str(Path(fmu_path).resolve())  # before leaving the directory it may be relative to
    monkeypatch.delenv("EELSWIMMER_FMU", raising=False)
    monkeypatch.chdir(tmp_path)
    actions = np.random.default_rng(4).uniform(-1, 1, (25, 2, 1)).astype(np.float32)
    results = {}
    for mode in ("async", "sync"):
        if mode == "async":
            envs = gymnasium.vector.AsyncVectorEnv([functools.partial(_make_heading, fmu)] * 2,
                                                   context="spawn")
        else:
            envs = gymnasium.make_vec("EelSwimmer/Heading-v0", num_envs=2, vectorization_mode="sync", fmu=fmu)
        try:
            obs, _ = envs.reset(seed=[5, 6])
            rows = [obs]
            for a in actions:
                obs, reward, *_ = envs.step(a)
                rows.append(obs)
            results[mode] = np.array(rows)
            assert list(envs.get_attr("fmu_path")) == [fmu, fmu]
        finally:
            envs.close()
    assert results["async"].tobytes() == results["sync"].tobytes()
    assert results["async"][:, 0].tobytes() != results["async"][:, 1].tobytes()


def test_make_vec_async_builds_the_envs_from_their_spec_in_spawned_processes(fmu_path):
    envs = gymnasium.make_vec("EelSwimmer/DepthHeading-v0", num_envs=2, vectorization_mode="async",
                              vector_kwargs={"context": "spawn"}, fmu=fmu_path)
    try:
        obs, _ = envs.reset(seed=0)
        obs, reward, terminated, truncated, info = envs.step(np.zeros((2, 2), dtype=np.float32))
        assert obs.shape == (2, 9) and obs.dtype == np.float32 and reward.shape == (2,)
        assert np.all(info["time"] == H)
    finally:
        envs.close()


# ---------------------------------------------------------------- rendering


@pytest.mark.parametrize("env_id, shape", [("EelSwimmer/Heading-v0", (320, 320, 3)),
                                           ("EelSwimmer/Waypoints-v0", (320, 320, 3)),
                                           ("EelSwimmer/DepthHeading-v0", (320, 640, 3))])
def test_rgb_array_frames_have_their_shape_and_change_as_the_swimmer_moves(make, env_id, shape):
    env = make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    first = env.render()
    assert first.shape == shape and first.dtype == np.uint8
    assert env.render().tobytes() == first.tobytes(), "the same state draws the same frame"
    n = env.action_space.shape[0]
    for _ in range(10):
        env.step(np.full(n, 0.5, dtype=np.float32))
    second = env.render()
    changed = np.any(first != second, axis=2)
    assert changed.mean() > 0.002, "the body, the path and the time moved"
    body = np.all(second == (40, 60, 80), axis=2)
    assert body.sum() > 100, "the body is drawn"
    if shape[1] == 640:
        assert body[:, :320].any() and body[:, 320:].any(), "in both views"


def test_render_without_a_render_mode_returns_none(make):
    env = make("EelSwimmer/Heading-v0")
    env.reset(seed=0)
    with warnings.catch_warnings(record=True):
        warnings.simplefilter("always")
        assert env.unwrapped.render() is None


def test_the_schematic_body_passes_through_nose_centre_of_mass_and_tail():
    nose, com, tail = (0.0, 0.0, 0.0), (-0.4, 0.1, -0.05), (-1.0, 0.05, 0.0)
    curve = body_curve(nose, com, tail, samples=2001)
    assert np.allclose(curve[0], nose) and np.allclose(curve[-1], tail)
    assert np.min(np.linalg.norm(curve - np.array(com), axis=1)) < 1e-3
