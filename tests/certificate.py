"""Test helper: the H∞ certificate of Chen's law, measured in simulation (Siqueira & Terra, Section 4; docs/design.md §5).

On the nominal plant the closed loop is M_cc ż1 + (C_cc + R⁻¹) z1 = d, and the design guarantees
∫(x̃ᵀQx̃ + uᵀRu) dt ≤ γ² ∫dᵀd dt from x̃(0) = 0. Here d is observed: d = M_cc T11 Δ with Δ the
controlled joints' acceleration minus the commanded one (for a fully actuated arm M_cc Δ = δ =
M0 q̈ + C0 q̇ + F0 + G0 − τ, the definition of docs/design.md §5; in an underactuated phase the same Δ is what
the disturbance does to the controlled block). The acceleration is the change of q̇ over one control
step, so run the environment with ``frame_skip=1`` (1 ms) for an accurate integral.
"""

from __future__ import annotations

import numpy as np


def hinf_certificate(env, policy, seed: int, options=None) -> dict:
    """Integrals of the H∞ inequality over one episode (stopping when the phase changes).

    Works for both forms of the law: x̃ = [q̃̇; q̃] (``hinf``) and [q̃̇; q̃; ∫q̃] (``hinf-i``, whose
    signals take the integral its ``predict`` used). Returns ``cost`` = ∫(x̃ᵀQx̃ + uᵀRu)dt,
    ``disturbance`` = ∫dᵀd dt, ``ratio`` = sqrt(cost / disturbance) (the certificate says ratio ≤ γ),
    ``gamma`` and ``steps``.
    """
    u = env.unwrapped
    obs, _ = env.reset(seed=seed, options=options)
    dt, cost, dist, steps, phase = u.dt, 0.0, 0.0, 0, None
    while True:
        action, _ = policy.predict(obs)
        sig = policy.design_signals(obs, getattr(policy, "last_integral", None))
        if phase is None:
            phase, c = sig["phase"], list(u.plan[sig["phase"]].controlled)
        qd_before = u.physics.qd[c]
        obs, _, terminated, truncated, info = env.step(action)
        delta = (u.physics.qd[c] - qd_before) / dt - sig["qdd_c"][0]
        d = sig["M_cc"][0] @ sig["T11"] @ delta
        x = sig["x"][0]
        cost += (x @ sig["Q"] @ x + sig["u"][0] @ sig["R"] @ sig["u"][0]) * dt
        dist += float(d @ d) * dt
        steps += 1
        if terminated or truncated or info["phase"] != phase:
            break
    return {"cost": cost, "disturbance": dist, "ratio": float(np.sqrt(cost / dist)) if dist > 0 else np.inf,
            "gamma": sig["gamma"], "steps": steps}
