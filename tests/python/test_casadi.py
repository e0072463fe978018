"""CasADi 3.8 on the Model Exchange FMU (docs/importers.md, "CasADi"): the ODE as a
CasADi function of (x, u) is the FMU's own right-hand side bit for bit, its exact
Jacobians (fmi2GetDirectionalDerivative) match central differences, and a CVODES
integrator over one gait period, with forward sensitivities, reproduces the
Co-Simulation FMU's state and its sensitivity to the turn input."""
import casadi as ca
import numpy as np
import pytest
from fmpy.fmi2 import fmi2Real

from eelswimmer import STATE_COUNT, Swimmer, model_exchange
from eelswimmer import casadi as ec

PERIOD = 0.75  # s: the default gait's (gait.frequency 4/3 Hz)
WARM = {"initial.speed": 0.75}
TURNING = {"gait.turn_curvature": 0.4, "gait.pitch_amplitude": 0.05, "gait.dive_curvature": 0.2}


@pytest.fixture(scope="module")
def dae(fmu_path):
    return ec.dae_builder(fmu_path)


@pytest.fixture(scope="module")
def f(dae):
    return ec.ode_function(dae)


@pytest.fixture(scope="module")
def swimming(fmu_path):
    """A state after eight beats of straight swimming."""
    x, _ = ec.steady_state(8, WARM, fmu_path)
    return np.array(x).ravel()


def fmu_derivatives(fmu_path, x, inputs):
    """fmi2GetDerivatives at x through fmpy's own Model Exchange calls."""
    m = model_exchange(fmu_path, inputs)
    m.setContinuousStates((fmi2Real * STATE_COUNT)(*x), STATE_COUNT)
    dx = (fmi2Real * STATE_COUNT)()
    m.getDerivatives(dx, STATE_COUNT)
    m.terminate()
    m.freeInstance()
    return np.array(dx)


def test_the_builder_sees_the_fmus_interface_and_its_start_state_comes_from_the_package(dae, fmu_path):
    assert (len(dae.x()), len(dae.u())) == (67, 24)
    assert "cycle.count" not in dae.y(), "CasADi reads outputs with fmi2GetReal: Real outputs only"
    assert len(dae.y()) == 58
    assert np.all(np.array(dae.start(dae.x())) == 0.0), "states are calculated: no start in the description"
    x0 = np.array(ec.start_state({"initial.heading": 0.3}, fmu_path)).ravel()
    assert np.linalg.norm(x0[3:7]) == pytest.approx(1.0)
    assert x0[3:7].tolist() != [0.0] * 4


def test_the_ode_is_the_fmus_right_hand_side_bit_for_bit(dae, f, fmu_path, swimming):
    x0 = np.array(ec.start_state(None, fmu_path)).ravel()
    for x, inputs in [(x0, {}), (swimming, TURNING)]:
        u = ec.input_vector(dae, inputs)
        ode = np.array(f(x, u)).ravel()
        expected = fmu_derivatives(fmu_path, x, inputs)
        # Equal as numbers, so bit for bit but for the sign of a zero: CasADi sends
        # only the values that differ from those it last sent, comparing with ==,
        # so a state at -0.0 in the FMU stays there when CasADi's x holds +0.0.
        assert np.array_equal(ode, expected)


def test_an_output_function_reads_the_named_outputs_at_the_state_given(dae, fmu_path):
    start = {"initial.x": 1.5, "initial.heading": 0.3}
    x0 = ec.start_state(start, fmu_path)
    h = ec.output_function(["head.x", "head.heading"], fmu_path)
    assert np.array(h(x0, ec.input_vector(dae))).ravel() == pytest.approx([1.5, 0.3], abs=1e-12)
    with pytest.raises(KeyError, match="cycle.count"):
        ec.output_function(["cycle.count"], fmu_path)


def test_a_state_the_model_cannot_take_fails_the_evaluation(dae, f):
    with pytest.raises(RuntimeError, match="Evaluation failed"):
        f(np.zeros(67), ec.input_vector(dae))


def central_differences(f, x, u, wrt):
    """Columns of d f / d (x or u) by central differences, step 1e-6 of each variable's size."""
    base = {"x": np.array(x, float), "u": np.array(u, float).ravel()}
    columns = []
    for j in range(base[wrt].size):
        h = 1e-6 * max(1.0, abs(base[wrt][j]))
        plus, minus = dict(base), dict(base)
        plus[wrt] = base[wrt].copy()
        minus[wrt] = base[wrt].copy()
        plus[wrt][j] += h
        minus[wrt][j] -= h
        columns.append((np.array(f(plus["x"], plus["u"])).ravel()
                        - np.array(f(minus["x"], minus["u"])).ravel()) / (2 * h))
    return np.array(columns).T


def test_the_exact_jacobians_match_central_differences(dae, f, swimming):
    u = ec.input_vector(dae, TURNING)
    jac = f.jacobian()
    dfdx, dfdu = (np.array(ca.densify(j)) for j in jac(swimming, u, f(swimming, u)))
    worst = {}
    for name, exact, wrt in [("x", dfdx, "x"), ("u", dfdu, "u")]:
        fd = central_differences(f, swimming, u, wrt)
        scale = np.abs(fd).max(axis=1, keepdims=True) + 1e-3
        worst[name] = float(np.max(np.abs(exact - fd) / scale))
    print("largest difference / row scale:", worst)
    assert worst["x"] < 1e-5 and worst["u"] < 1e-5, worst


def co_simulation(fmu_path, x_start_beats, inputs, rel_tol=1e-12):
    """The state one period after `x_start_beats` beats of straight swimming, the
    inputs set at that communication point, integrated by the FMU itself. The central
    differences below divide this run's integration error by 2 h = 2e-4: at rel_tol
    1e-11, whose positions are held to the body length, that noise alone is 1.4e-5 of
    the sensitivity; at 1e-12 the difference is 2.5e-6 (at 1e-13 round-off grows again)."""
    with Swimmer({**WARM, "solver.rel_tol": rel_tol, "solver.abs_tol": 1e-13}, fmu=fmu_path) as s:
        s.advance_to(x_start_beats * PERIOD)
        x = s.continuous_state()
        s.set(inputs)
        s.advance_to((x_start_beats + 1) * PERIOD)
        return x, s.continuous_state()


def test_cvodes_over_one_period_with_forward_sensitivities_reproduces_co_simulation(dae, f, fmu_path):
    x_sym, w = ca.MX.sym("x", 67), ca.MX.sym("turn")
    names = dae.u()
    u_const = ec.input_vector(dae)
    k = names.index("gait.turn_curvature")
    u = ca.vertcat(u_const[:k], w, u_const[k + 1:])
    integrator = ca.integrator("F", "cvodes", {"x": x_sym, "p": w, "ode": f(x_sym, u)}, 0.0, PERIOD,
                               {"reltol": 1e-10, "abstol": 1e-12, **ec.FORWARD})
    x0_sym = ca.MX.sym("x0", 67)
    xf = integrator(x0=x0_sym, p=w)["xf"]
    one_period = ca.Function("one_period", [x0_sym, w], [xf, ca.jacobian(xf, w)], ec.FORWARD)
    turn, h = 0.5, 1e-4
    x0, x1 = co_simulation(fmu_path, 8, {"gait.turn_curvature": turn})
    xf_num, sensitivity = (np.array(v).ravel() for v in one_period(x0, turn))
    scale = np.maximum(np.abs(x1), 1e-2)
    state_error = float(np.max(np.abs(xf_num - x1) / scale))
    _, plus = co_simulation(fmu_path, 8, {"gait.turn_curvature": turn + h})
    _, minus = co_simulation(fmu_path, 8, {"gait.turn_curvature": turn - h})
    fd = (plus - minus) / (2 * h)
    sens_error = float(np.max(np.abs(sensitivity - fd)) / np.max(np.abs(fd)))
    print(f"one period: state {state_error:.2e} of scale, d x / d turn {sens_error:.2e} of its largest")
    assert state_error < 1e-7
    assert sens_error < 1e-5
    assert np.max(np.abs(fd)) > 1e-3, "the turn input moves the state within one period"
