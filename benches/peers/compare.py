"""gaitdyn side by side with MuJoCo and Pinocchio on the same chain (benchmark only).

The chain is gaitdyn's Phase 2 (heel pivot): the right heel is pinned at the origin, seven
hinge joints, no contact. It is built from gaitdyn's own Table A1 parameters, first checked
for agreement (points, mass matrix, accelerations at random states, one RK4 trajectory),
then timed in one process. Writes results.md beside this file.

    python compare.py [--skip-cargo] [--quick] [--out results.md]

Coordinates. gaitdyn: absolute angles θ (CCW from +x, of each segment's vector pointing up
the body). Peers: relative hinge angles q along the tree
heel → r_foot → r_shank → r_thigh → {HAT, l_thigh → l_shank → l_foot}, with every body's
local x axis along its segment vector, so that θ = T q with the constant matrix T below
(θ̇ = T q̇, θ̈ = T q̈). Joint moments: gaitdyn's M_j acts +M on the distal segment and −M on
the proximal one, i.e. generalised forces on θ are Q_θ = S M (S is 7 × 6, entries ±1). By
virtual work, Q_θ·δθ = Q_θ·T δq, so the generalised forces on q are Q_q = Tᵀ S M. Its first
entry (the heel hinge) is Σ Q_θ = 0: the heel pivot is unactuated; joints 2…7 get a motor
each (MuJoCo) or τ (Pinocchio) equal to Q_q[1:].
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
import timeit
from pathlib import Path

import numpy as np

import gaitdyn
import mujoco
import pinocchio as pin
from mujoco import rollout

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
# cargo puts criterion's output under $CARGO_TARGET_DIR when it is set (else ./target).
CRITERION_JSON = (
    Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    / "criterion/onyshko_winter_accelerations/phase2/new/estimates.json"
)

PHASE = 2
H = 1e-4
T_SIM = 0.55
NSTEP = round(T_SIM / H)  # 5500

# θ = T q: segment order θ1 r_foot, θ2 r_shank, θ3 r_thigh, θ4 HAT, θ5 l_thigh, θ6 l_shank,
# θ7 l_foot; each row sums the hinge angles on the path from the heel.
PARENT = [-1, 0, 1, 2, 2, 4, 5]  # parent segment of each segment in the peers' tree
T = np.zeros((7, 7))
for i in range(7):
    j = i
    while j >= 0:
        T[i, j] = 1.0
        j = PARENT[j]
TINV = np.linalg.inv(T)

# (distal, proximal) segments of M_ra, M_rk, M_rh, M_lh, M_lk, M_la
JOINTS = [(0, 1), (1, 2), (2, 3), (4, 3), (5, 4), (6, 5)]
S = np.zeros((7, 6))
for k, (distal, proximal) in enumerate(JOINTS):
    S[distal, k] += 1.0
    S[proximal, k] -= 1.0
TAU_MAP = T.T @ S  # 7 × 6: generalised forces on q from the six moments
assert np.allclose(TAU_MAP[0], 0.0), "heel hinge must be unactuated"


def rot(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s], [s, c]])


def e(a: float) -> np.ndarray:
    return np.array([np.cos(a), np.sin(a)])


class Chain:
    """The Phase 2 chain in body-local coordinates (x along each segment vector)."""

    def __init__(self, p: dict[str, float]):
        self.p = p
        B, A, al, be = p["B"], p["A"], p["alpha"], p["beta"]
        K = B * e(be)  # flat foot, heel at the origin
        Tt = K - 2 * A * e(al)
        self.K_flat, self.T_flat = K, Tt
        foot_cg_local = rot(-be) @ (0.5 * (K + Tt))
        D, E, F, G, Hh = p["D"], p["E"], p["F"], p["G"], p["H"]
        # name, parent, joint position in the parent's frame, CG in own frame, mass, inertia
        self.bodies = [
            ("r_foot", -1, (0.0, 0.0), tuple(foot_cg_local), p["m_f"], p["I_f"]),
            ("r_shank", 0, (B, 0.0), (D, 0.0), p["m_s"], p["I_s"]),
            ("r_thigh", 1, (D + E, 0.0), (F, 0.0), p["m_t"], p["I_t"]),
            ("hat", 2, (F + G, 0.0), (Hh, 0.0), p["m_h"], p["I_h"]),
            ("l_thigh", 2, (F + G, 0.0), (-G, 0.0), p["m_t"], p["I_t"]),
            ("l_shank", 4, (-(F + G), 0.0), (-E, 0.0), p["m_s"], p["I_s"]),
            ("l_foot", 5, (-(D + E), 0.0), (-A, 0.0), p["m_f"], p["I_f"]),
        ]
        self.joint_names = ["heel", "r_ankle", "r_knee", "r_hip", "l_hip", "l_knee", "l_ankle"]

    def points(self, theta: np.ndarray) -> dict[str, np.ndarray]:
        """Forward kinematics from the local description (to check against gaitdyn)."""
        origin, cg = [], []
        for i, (_, parent, jpos, com, _, _) in enumerate(self.bodies):
            o = np.zeros(2) if parent < 0 else origin[parent] + rot(theta[parent]) @ jpos
            origin.append(o)
            cg.append(o + rot(theta[i]) @ np.array(com))
        p = self.p
        r_toe = rot(theta[0] - p["beta"]) @ self.T_flat
        l_ankle = origin[6]
        l_toe = l_ankle - 2 * p["A"] * e(theta[6])
        l_heel = l_ankle + rot(theta[6] - p["alpha"]) @ (-self.K_flat)
        names = ["right_foot_cg", "right_shank_cg", "right_thigh_cg", "hat_cg",
                 "left_thigh_cg", "left_shank_cg", "left_foot_cg"]
        out = dict(zip(names, cg))
        out.update(right_heel=origin[0], right_ankle=origin[1], right_knee=origin[2],
                   right_hip=origin[3], left_hip=origin[4], left_knee=origin[5],
                   left_ankle=l_ankle, right_toe=r_toe, left_toe=l_toe, left_heel=l_heel)
        return out

    def mjcf(self) -> str:
        def f(x):
            return repr(float(x))

        g = self.p["g"]
        lines = [
            '<mujoco model="gaitdyn_phase2_heel_pivot">',
            '  <compiler angle="radian" inertiafromgeom="false"/>',
            f'  <option timestep="{f(H)}" integrator="RK4" gravity="0 {f(-g)} 0">',
            '    <flag contact="disable"/>',
            "  </option>",
            "  <worldbody>",
        ]
        children: dict[int, list[int]] = {i: [] for i in range(-1, 7)}
        for i, b in enumerate(self.bodies):
            children[b[1]].append(i)

        def emit(i: int, depth: int) -> None:
            name, _, jpos, com, m, inertia = self.bodies[i]
            pad = "  " * depth
            lines.append(f'{pad}<body name="{name}" pos="{f(jpos[0])} {f(jpos[1])} 0">')
            lines.append(f'{pad}  <joint name="{self.joint_names[i]}" type="hinge" '
                         'axis="0 0 1" pos="0 0 0"/>')
            lines.append(f'{pad}  <inertial pos="{f(com[0])} {f(com[1])} 0" mass="{f(m)}" '
                         f'diaginertia="{f(inertia)} {f(inertia)} {f(inertia)}"/>')
            for c in children[i]:
                emit(c, depth + 1)
            lines.append(f"{pad}</body>")

        for c in children[-1]:
            emit(c, 2)
        lines += ["  </worldbody>", "  <actuator>"]
        for jn in self.joint_names[1:]:
            lines.append(f'    <motor name="tau_{jn}" joint="{jn}" gear="1"/>')
        lines += ["  </actuator>", "</mujoco>"]
        return "\n".join(lines) + "\n"

    def pinocchio(self) -> pin.Model:
        model = pin.Model()
        model.gravity = pin.Motion(np.array([0.0, -self.p["g"], 0.0]), np.zeros(3))
        ids = []
        for i, (_, parent, jpos, com, m, inertia) in enumerate(self.bodies):
            parent_id = 0 if parent < 0 else ids[parent]
            placement = pin.SE3(np.eye(3), np.array([jpos[0], jpos[1], 0.0]))
            jid = model.addJoint(parent_id, pin.JointModelRZ(), placement, self.joint_names[i])
            model.appendBodyToJoint(
                jid, pin.Inertia(m, np.array([com[0], com[1], 0.0]), np.eye(3) * inertia),
                pin.SE3.Identity())
            ids.append(jid)
        return model


# ---------------------------------------------------------------- statistics & machine
def summary(samples) -> dict:
    a = np.asarray(samples, dtype=float)
    q1, med, q3 = np.percentile(a, [25, 50, 75])
    return {"median": float(med), "iqr": float(q3 - q1), "n": len(a)}


def load() -> str:
    return "{:.2f} {:.2f} {:.2f}".format(*os.getloadavg())


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def per_call(stmt: str, env: dict, number: int, repeat: int) -> dict:
    """Seconds per call of ``stmt`` (timeit: the statement is inlined, no wrapper call)."""
    times = timeit.Timer(stmt, globals=env).repeat(repeat=repeat, number=number)
    return summary(np.array(times) / number)


def wall(fn, repeat: int) -> dict:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return summary(out)


def relerr(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


# ------------------------------------------------------------------------------- main
def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-cargo", action="store_true",
                    help="use the existing criterion estimates instead of running cargo bench")
    ap.add_argument("--quick", action="store_true", help="few repetitions (smoke test)")
    ap.add_argument("--out", default=str(HERE / "results.md"))
    args = ap.parse_args()
    quick = args.quick
    loads = {"start": load()}

    # ---- Rust time first (cargo would disturb the Python timings otherwise)
    if not args.skip_cargo:
        print("cargo bench --bench dynamics -- accelerations/phase2 ...", flush=True)
        subprocess.run(["cargo", "bench", "--bench", "dynamics", "--", "accelerations/phase2"],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        loads["after cargo bench"] = load()
    est = json.loads(CRITERION_JSON.read_text())
    rust_ns = est["median"]["point_estimate"]
    rust_mad_ns = est["median_abs_dev"]["point_estimate"]
    rust_ci = est["median"]["confidence_interval"]

    gd = gaitdyn.OnyshkoWinter()
    P = gd.params
    chain = Chain(P)

    # ---- geometry: points of the local description vs gaitdyn's model.points
    rng = np.random.default_rng(20240607)
    nominal = np.array([1.05, 1.75, 1.85, 1.57, 1.30, 1.10, 2.30])
    geo_err = 0.0
    for _ in range(100):
        th = nominal + rng.uniform(-0.3, 0.3, 7)
        ref = gd.points(PHASE, th)
        mine = chain.points(th)
        assert set(mine) == set(ref), set(ref) ^ set(mine)
        geo_err = max(geo_err, max(np.max(np.abs(mine[k] - ref[k])) for k in ref))

    # ---- peers
    xml = chain.mjcf()
    (HERE / "chain.xml").write_text(xml)
    mm = mujoco.MjModel.from_xml_string(xml)
    md = mujoco.MjData(mm)
    pm = chain.pinocchio()
    pdat = pm.createData()
    assert mm.nq == mm.nv == pm.nq == pm.nv == 7 and mm.nu == 6

    # ---- agreement at 100 random states
    err = {"pin_acc": 0.0, "mj_acc": 0.0, "pin_M": 0.0, "mj_M": 0.0, "pin_mj_acc": 0.0}
    Mfull = np.zeros((7, 7))
    for _ in range(100):
        th = nominal + rng.uniform(-0.2, 0.2, 7)
        om = rng.uniform(-2.0, 2.0, 7)
        mo = rng.uniform(-50.0, 50.0, 6)
        acc = gd.accelerations(PHASE, th, om, mo)
        q, v, tau = TINV @ th, TINV @ om, TAU_MAP @ mo
        a_pin = T @ pin.aba(pm, pdat, q, v, tau)
        md.qpos[:], md.qvel[:], md.ctrl[:] = q, v, tau[1:]
        mujoco.mj_forward(mm, md)
        a_mj = T @ md.qacc
        err["pin_acc"] = max(err["pin_acc"], relerr(a_pin, acc))
        err["mj_acc"] = max(err["mj_acc"], relerr(a_mj, acc))
        err["pin_mj_acc"] = max(err["pin_mj_acc"], relerr(a_pin, a_mj))
        # mass matrices in q: Tᵀ [a_ij] T
        Mq = T.T @ gd.mass_matrix(PHASE, th) @ T
        Mp = pin.crba(pm, pdat, q)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        mujoco.mj_fullM(mm, md, Mfull)  # MuJoCo 4 signature
        err["pin_M"] = max(err["pin_M"], relerr(Mp, Mq))
        err["mj_M"] = max(err["mj_M"], relerr(Mfull, Mq))
    ok = err["pin_acc"] <= 1e-9 and err["mj_acc"] <= 1e-9
    print("agreement:", {k: f"{v:.2e}" for k, v in err.items()}, "geometry", f"{geo_err:.1e}",
          flush=True)

    # ---- the benchmark state: an (unstable) equilibrium of the heel pivot, so that gaitdyn's
    # step runs the whole 0.55 s in Phase 2 without an event. θ4 (HAT) is chosen to put the
    # centre of mass over the heel; the constant moments then zero every θ̈.
    masses = {"right_foot_cg": P["m_f"], "right_shank_cg": P["m_s"],
              "right_thigh_cg": P["m_t"], "hat_cg": P["m_h"], "left_thigh_cg": P["m_t"],
              "left_shank_cg": P["m_s"], "left_foot_cg": P["m_f"]}

    def com_x(th):
        pts = gd.points(PHASE, th)
        return sum(m * pts[k][0] for k, m in masses.items()) / sum(masses.values())

    th0 = nominal.copy()
    a_, b_ = th0[3], th0[3] - 0.2
    for _ in range(50):
        ta, tb = th0.copy(), th0.copy()
        ta[3], tb[3] = a_, b_
        fa, fb = com_x(ta), com_x(tb)
        if abs(fb) < 1e-15 or fa == fb:
            break
        a_, b_ = b_, b_ - fb * (b_ - a_) / (fb - fa)
    th0[3] = b_
    z7, z6 = np.zeros(7), np.zeros(6)
    a0 = gd.accelerations(PHASE, th0, z7, z6)
    Bm = np.column_stack([gd.accelerations(PHASE, th0, z7, np.eye(6)[j]) - a0 for j in range(6)])
    M0 = np.linalg.lstsq(Bm, -a0, rcond=None)[0]
    eq_resid = float(np.max(np.abs(a0 + Bm @ M0)))
    schedule = gaitdyn.MomentSchedule.constant(M0)
    om0 = z7.copy()

    nstate = mujoco.mj_stateSize(mm, mujoco.mjtState.mjSTATE_FULLPHYSICS)

    def mj_initial(th, om):
        mujoco.mj_resetData(mm, md)
        md.qpos[:], md.qvel[:] = TINV @ th, TINV @ om
        st = np.empty(nstate)
        mujoco.mj_getState(mm, md, st, mujoco.mjtState.mjSTATE_FULLPHYSICS)
        return st

    ctrl0 = (TAU_MAP @ M0)[1:].reshape(1, 1, 6)
    qpos_slice = slice(1, 1 + mm.nq)  # FULLPHYSICS state: time, qpos, qvel, ...
    qvel_slice = slice(1 + mm.nq, 1 + mm.nq + mm.nv)

    # ---- trajectory agreement: a perturbed start (non-trivial motion), RK4 h = 1e-4, 0.2 s
    # (θ = T q is linear, so RK4 in θ and in q are the same method up to rounding)
    om_p = 1e-3 * np.array([1, -1, 1, -1, 1, -1, 1.0])
    n_tr = 2000
    r = gd.simulate(schedule, th0, om_p, phase=PHASE, integrator="rk4", h=H, t_max=n_tr * H,
                    record_dt=None)
    st = rollout.rollout(mm, md, mj_initial(th0, om_p)[None, :], ctrl0, nstep=n_tr)[0][0]
    traj = {
        "t_gd": float(r.t[-1]), "t_mj": float(st[-1, 0]), "status": r.status,
        "theta": relerr(T @ st[-1, qpos_slice], r.theta[-1]),
        "omega": relerr(T @ st[-1, qvel_slice], r.omega[-1]),
        "dtheta_max": float(np.max(np.abs(r.theta[-1] - th0))),
    }
    # Pinocchio in the same check: a Python RK4 loop over pin.aba
    tau0 = TAU_MAP @ M0

    def pin_rk4(q, v, n):
        aba = pin.aba
        for _ in range(n):
            k1q, k1v = v, aba(pm, pdat, q, v, tau0).copy()
            q2, v2 = q + 0.5 * H * k1q, v + 0.5 * H * k1v
            k2q, k2v = v2, aba(pm, pdat, q2, v2, tau0).copy()
            q3, v3 = q + 0.5 * H * k2q, v + 0.5 * H * k2v
            k3q, k3v = v3, aba(pm, pdat, q3, v3, tau0).copy()
            q4, v4 = q + H * k3q, v + H * k3v
            k4q, k4v = v4, aba(pm, pdat, q4, v4, tau0).copy()
            q = q + H / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)
            v = v + H / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        return q, v

    qp, vp = pin_rk4(TINV @ th0, TINV @ om_p, n_tr)
    traj["pin_theta"] = relerr(T @ qp, r.theta[-1])
    print("trajectory:", traj, flush=True)

    # ---- timings: one forward-dynamics evaluation
    loads["before timings"] = load()
    rep, num = (5, 2000) if quick else (21, 10000)
    th, om, mo = nominal.copy(), rng.uniform(-2, 2, 7), rng.uniform(-50, 50, 6)
    q, v, tau = TINV @ th, TINV @ om, TAU_MAP @ mo
    md.qpos[:], md.qvel[:], md.ctrl[:] = q, v, tau[1:]
    # a one-joint Pinocchio model: the same aba binding (model, data, 3 vectors → vector)
    pm1 = pin.Model()
    j1 = pm1.addJoint(0, pin.JointModelRZ(), pin.SE3.Identity(), "j")
    pm1.appendBodyToJoint(j1, pin.Inertia(1.0, np.array([0.1, 0.0, 0.0]), np.eye(3) * 0.1),
                          pin.SE3.Identity())
    env = dict(gd=gd, th=th, om=om, mo=mo, pin=pin, pm=pm, pdat=pdat, q=q, v=v, tau=tau,
               mujoco=mujoco, mm=mm, md=md, u=tau[1:].copy(), pm1=pm1,
               pdat1=pm1.createData(), q1=q[:1].copy(), v1=v[:1].copy(), tau1=tau[:1].copy())
    t_eval = {
        "gd": per_call("gd.accelerations(2, th, om, mo)", env, num, rep),
        "pin": per_call("pin.aba(pm, pdat, q, v, tau)", env, num, rep),
        "pin_trivial": per_call("pin.integrate(pm, q, v)", env, num, rep),
        "pin_1joint": per_call("pin.aba(pm1, pdat1, q1, v1, tau1)", env, num, rep),
        "mj": per_call("mujoco.mj_forward(mm, md)", env, num, rep),
        "mj_set": per_call("md.qpos[:] = q; md.qvel[:] = v; md.ctrl[:] = u; "
                           "mujoco.mj_forward(mm, md)", env, num, rep),
    }
    print("eval:", {k: f"{x['median'] * 1e9:.0f} ns" for k, x in t_eval.items()}, flush=True)

    # ---- one simulated 0.55 s, RK4 h = 1e-4, constant moments, from the equilibrium
    loads["before single simulation"] = load()
    rep_sim = 3 if quick else 11
    r = gd.simulate(schedule, th0, om0, phase=PHASE, integrator="rk4", h=H, t_max=T_SIM,
                    record_dt=1e-2)
    sim_info = {"status": r.status, "t_end": float(r.t[-1]), "events": len(r.events),
                "drift": float(np.max(np.abs(r.theta[-1] - th0)))}
    init1 = mj_initial(th0, om0)[None, :]
    out1 = np.empty((1, NSTEP, nstate))
    st = rollout.rollout(mm, md, init1, ctrl0, nstep=NSTEP, state=out1)
    sim_info["mj_t_end"] = float(out1[0, -1, 0])
    sim_info["mj_drift"] = float(np.max(np.abs(T @ out1[0, -1, qpos_slice] - th0)))
    t_sim = {
        "gd": wall(lambda: gd.simulate(schedule, th0, om0, phase=PHASE, integrator="rk4", h=H,
                                       t_max=T_SIM, record_dt=1e-2), rep_sim),
        "gd_all": wall(lambda: gd.simulate(schedule, th0, om0, phase=PHASE, integrator="rk4",
                                           h=H, t_max=T_SIM, record_dt=None), rep_sim),
        "mj": wall(lambda: rollout.rollout(mm, md, init1, ctrl0, nstep=NSTEP, state=out1),
                   rep_sim),
        "pin_py": wall(lambda: pin_rk4(TINV @ th0, TINV @ om0, NSTEP), 3),
    }
    print("single sim:", {k: f"{x['median'] * 1e3:.2f} ms" for k, x in t_sim.items()},
          sim_info, flush=True)

    # ---- 1000 simulations on 2 threads
    loads["before 1000 simulations"] = load()
    nb = 100 if quick else 1000
    rep_b = 2 if quick else 5
    initb = np.tile(init1, (nb, 1))
    outb = np.empty((nb, NSTEP, nstate))
    tab = gaitdyn.sweep(gd, schedule, th0, om0, perturbations=[[] for _ in range(nb)],
                        phase=PHASE, threads=2, integrator="rk4", h=H, t_max=T_SIM)
    sweep_status = sorted(set(tab["status"].tolist()))
    datas = [mujoco.MjData(mm) for _ in range(2)]
    with rollout.Rollout(nthread=2) as ro:
        ro.rollout(mm, datas, initb, ctrl0, nstep=NSTEP, state=outb)  # warm-up
        t_batch = {
            "gd": wall(lambda: gaitdyn.sweep(gd, schedule, th0, om0,
                                             perturbations=[[] for _ in range(nb)],
                                             phase=PHASE, threads=2, integrator="rk4", h=H,
                                             t_max=T_SIM), rep_b),
            "mj": wall(lambda: ro.rollout(mm, datas, initb, ctrl0, nstep=NSTEP, state=outb),
                       rep_b),
        }
    batch_drift = float(np.max(np.abs(outb[:, -1, qpos_slice] @ T.T - th0)))
    print("batch:", {k: f"{x['median']:.2f} s" for k, x in t_batch.items()}, sweep_status,
          flush=True)
    loads["end"] = load()

    # ---- report
    def us(x):
        return f"{x * 1e6:.2f} µs"

    def ms(x):
        return f"{x * 1e3:.2f} ms"

    def iqr(d, scale):
        return f"{scale(d['iqr'])} ({100 * d['iqr'] / d['median']:.0f} %)"

    pin_cpp = t_eval["pin"]["median"] - t_eval["pin_trivial"]["median"]
    pin_cpp_b = (t_eval["pin"]["median"] - t_eval["pin_1joint"]["median"]) * 7 / 6
    gd_ev = t_eval["gd"]["median"]
    mj_per_eval_rollout = t_sim["mj"]["median"] / (4 * NSTEP)
    gd_per_eval_sim = t_sim["gd"]["median"] / (4 * NSTEP)
    rows = [
        ("**One forward-dynamics evaluation**", "", "", "", ""),
        ("gaitdyn `model.accelerations` (Python)", us(gd_ev), iqr(t_eval["gd"], us),
         f"{rep} × {num}", "1"),
        ("Pinocchio `pin.aba` (Python)", us(t_eval["pin"]["median"]), iqr(t_eval["pin"], us),
         f"{rep} × {num}", f"{t_eval['pin']['median'] / gd_ev:.2f}"),
        ("MuJoCo `mj_forward` (Python, state already in mjData)", us(t_eval["mj"]["median"]),
         iqr(t_eval["mj"], us), f"{rep} × {num}", f"{t_eval['mj']['median'] / gd_ev:.2f}"),
        ("MuJoCo set qpos/qvel/ctrl + `mj_forward` (Python)", us(t_eval["mj_set"]["median"]),
         iqr(t_eval["mj_set"], us), f"{rep} × {num}",
         f"{t_eval['mj_set']['median'] / gd_ev:.2f}"),
        ("gaitdyn Rust (criterion `accelerations/phase2`)", f"{rust_ns:.0f} ns",
         f"MAD {rust_mad_ns:.0f} ns; 95 % CI {rust_ci['lower_bound']:.0f}–"
         f"{rust_ci['upper_bound']:.0f} ns", "criterion", "1 (native)"),
        ("Pinocchio C++ aba, estimated (`pin.aba` − `pin.integrate`)", f"{pin_cpp * 1e9:.0f} ns",
         f"overhead call {t_eval['pin_trivial']['median'] * 1e9:.0f} ns", f"{rep} × {num}",
         f"{pin_cpp * 1e9 / rust_ns:.2f}"),
        ("Pinocchio C++ aba, estimated ((`pin.aba` 7 joints − 1 joint) × 7/6)",
         f"{pin_cpp_b * 1e9:.0f} ns",
         f"1-joint call {t_eval['pin_1joint']['median'] * 1e9:.0f} ns", f"{rep} × {num}",
         f"{pin_cpp_b * 1e9 / rust_ns:.2f}"),
        ("MuJoCo in C, per RK4 stage (rollout time / 4·5500)",
         f"{mj_per_eval_rollout * 1e9:.0f} ns", "from the row below", "", 
         f"{mj_per_eval_rollout * 1e9 / rust_ns:.2f}"),
        ("gaitdyn in Rust, per RK4 stage (simulate time / 4·5500)",
         f"{gd_per_eval_sim * 1e9:.0f} ns", "incl. event checks, recording", "",
         f"{gd_per_eval_sim * 1e9 / rust_ns:.2f}"),
        (f"**One simulated {T_SIM} s, RK4 h = 1e-4 ({NSTEP} steps), 1 thread**", "", "", "", ""),
        ("gaitdyn `model.simulate(record_dt=1e-2)`", ms(t_sim["gd"]["median"]),
         iqr(t_sim["gd"], ms), f"{rep_sim}", "1"),
        ("gaitdyn `model.simulate(record_dt=None)` (every step recorded)",
         ms(t_sim["gd_all"]["median"]), iqr(t_sim["gd_all"], ms), f"{rep_sim}",
         f"{t_sim['gd_all']['median'] / t_sim['gd']['median']:.2f}"),
        ("MuJoCo `rollout.rollout` (C loop, full state every step)", ms(t_sim["mj"]["median"]),
         iqr(t_sim["mj"], ms), f"{rep_sim}",
         f"{t_sim['mj']['median'] / t_sim['gd']['median']:.2f}"),
        ("Pinocchio: Python RK4 loop over `pin.aba`", ms(t_sim["pin_py"]["median"]),
         iqr(t_sim["pin_py"], ms), "3",
         f"{t_sim['pin_py']['median'] / t_sim['gd']['median']:.1f}"),
        (f"**{nb} simulations of {T_SIM} s, 2 threads**", "", "", "", ""),
        ("gaitdyn `sweep(threads=2, integrator=\"rk4\")`", f"{t_batch['gd']['median']:.2f} s",
         iqr(t_batch["gd"], lambda x: f"{x:.2f} s"), f"{rep_b}", "1"),
        ("MuJoCo `rollout.Rollout(nthread=2)`", f"{t_batch['mj']['median']:.2f} s",
         iqr(t_batch["mj"], lambda x: f"{x:.2f} s"), f"{rep_b}",
         f"{t_batch['mj']['median'] / t_batch['gd']['median']:.2f}"),
    ]
    cpu = cpu_model()
    md_lines = [
        "# gaitdyn vs MuJoCo vs Pinocchio on the Phase 2 chain",
        "",
        f"Generated by `benches/peers/run.sh` (compare.py) on {time.strftime('%Y-%m-%d %H:%M %Z')}.",
        "",
        "## Machine",
        "",
        f"* nproc: {os.cpu_count()}; CPU: {cpu}",
        f"* load average (1, 5, 15 min) at each stage: "
        + "; ".join(f"{k}: {v}" for k, v in loads.items()),
        "* the machine was shared with other builds: expect noise; IQR given per row",
        f"* Python {platform.python_version()}, gaitdyn {gaitdyn.__version__}, "
        f"mujoco {mujoco.__version__}, pin {pin.__version__}, numpy {np.__version__}",
        "",
        "## Agreement (100 random states: θ = nominal ± 0.2 rad, θ̇ ∈ ±2 rad/s, M ∈ ±50 N·m)",
        "",
        "| check | max relative error (max-norm) |",
        "|---|---|",
        f"| geometry: local chain vs `model.points(2, θ)`, 17 points, 100 postures | "
        f"{geo_err:.1e} m (absolute) |",
        f"| θ̈: Pinocchio `aba` vs gaitdyn | {err['pin_acc']:.1e} |",
        f"| θ̈: MuJoCo `mj_forward` qacc vs gaitdyn | {err['mj_acc']:.1e} |",
        f"| θ̈: Pinocchio vs MuJoCo | {err['pin_mj_acc']:.1e} |",
        f"| mass matrix in q: Pinocchio `crba` vs Tᵀ[a_ij]T | {err['pin_M']:.1e} |",
        f"| mass matrix in q: MuJoCo `mj_fullM` vs Tᵀ[a_ij]T | {err['mj_M']:.1e} |",
        f"| RK4 trajectory, {n_tr} steps from a perturbed equilibrium (|Δθ| grows to "
        f"{traj['dtheta_max']:.2f} rad): MuJoCo θ, θ̇ vs gaitdyn | {traj['theta']:.1e}, "
        f"{traj['omega']:.1e} |",
        f"| same trajectory: Python RK4 over `pin.aba`, θ vs gaitdyn | {traj['pin_theta']:.1e} |",
        "",
        f"Tolerance 1e-9 on θ̈: **{'passed' if ok else 'FAILED'}**.",
        "",
        "## Timings (medians)",
        "",
        "Ratio: time / gaitdyn's time in the same block (> 1: gaitdyn faster); for the native "
        "rows, / the Rust criterion median.",
        "",
        "| what | median | IQR (of median) | repetitions | ratio |",
        "|---|---|---|---|---|",
    ]
    md_lines += [f"| {a} | {b} | {c} | {d} | {e_} |" for a, b, c, d, e_ in rows]
    md_lines += [
        "",
        "## How",
        "",
        "* Chain: gaitdyn's Phase 2 (right heel pinned at the origin, 7 hinges about z, gravity "
        "−y, no contact), built from `gaitdyn.OnyshkoWinter().params`; each body's x axis "
        "along its segment vector, so θ = T q (relative hinge angles q, constant T), "
        "θ̇ = T q̇, θ̈ = T q̈. Joint torques by virtual work: τ = Tᵀ S M, with S the ±1 map "
        "of the six moments onto the absolute equations; τ_heel = 0. MJCF: `chain.xml` "
        "(written beside this file; `<option integrator=\"RK4\" timestep=\"1e-4\"/>`, "
        "`<flag contact=\"disable\"/>`, six motors).",
        "* Simulated state: an unstable equilibrium of the heel pivot (θ4 chosen so the "
        "centre of mass is over the heel, the six constant moments solve θ̈ = 0; "
        f"residual {eq_resid:.0e} rad/s²), so gaitdyn's step stays in Phase 2 for the whole "
        f"{T_SIM} s (status `{sim_info['status']}`, t_end {sim_info['t_end']:.4f} s, "
        f"{sim_info['events']} events; MuJoCo t_end {sim_info['mj_t_end']:.4f} s) and "
        "both do the same 5500 fixed RK4 steps; the cost per step does not depend on the "
        "state (no contact, no adaptivity). Drift from the equilibrium by 0.55 s: "
        f"gaitdyn {sim_info['drift']:.1e} rad, MuJoCo {sim_info['mj_drift']:.1e} rad; "
        f"{nb}-run batch {batch_drift:.1e} rad; sweep statuses {sweep_status}. A "
        "perturbed start falls into LHS after ≈ 0.3 s, which is why the timed runs use the "
        "equilibrium; the perturbed start is used for the trajectory check (first 0.2 s).",
        "* Batch: the same initial state in every run (gaitdyn: `perturbations=[[]]*n`, "
        "returns a summary table; MuJoCo: writes the full state of every step into a "
        f"preallocated ({nb}, {NSTEP}, {nstate}) array, thread pool created once, one "
        "warm-up call not timed).",
        "* Per-call timings use `timeit` with the call inlined in the timed statement "
        f"(no wrapper function); {rep} repetitions of {num} calls; median and IQR over the "
        "repetitions. Simulation timings are wall-clock per call.",
        "* Pinocchio's C++ `aba` time is not exposed directly: it is estimated as the "
        "per-call time of `pin.aba(model, data, q, v, tau)` minus that of "
        "`pin.integrate(model, q, v)` — a call through the same bindings with vector "
        "arguments and a vector result whose C++ work is seven additions. It is an estimate "
        "(aba converts one argument more). A second estimate times `pin.aba` on a one-joint "
        "model (same binding, same argument kinds, one joint of work) and extrapolates the "
        "per-joint difference to 7 joints. MuJoCo's C time per RK4 stage from the rollout "
        "is a second native figure (RK4 = 4 stages; includes MuJoCo's full pipeline).",
        "* Rust figure: `cargo bench --bench dynamics -- accelerations/phase2` (criterion; "
        "random states near the walking posture), `median.point_estimate` of "
        "`$CARGO_TARGET_DIR/criterion/onyshko_winter_accelerations/phase2/new/estimates.json` (`target/` by default).",
    ]
    Path(args.out).write_text("\n".join(md_lines) + "\n")
    print(f"wrote {args.out}")
    if not ok:
        sys.exit(1)


if __name__ == "__main__":
    main()
