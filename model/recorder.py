"""Recording of an Exudyn run on an equally spaced output grid, with divergence checks.

The solver's steps are uneven where it reduces the step, measured data are not: the recorder
interpolates the chosen coordinates linearly between the states before and after each step onto
``k * dt_out``.  It reads the system vectors only where an output or a divergence check needs
them: at the state that reaches an output time (taken as it is when it lies on it, as with a
step that divides the output interval), at the state before it when the coming step could pass
over the output time without landing on it, and for a check, which rides on those reads once
``check_every`` steps have passed and forces a read after twice that.  Used from a pre-step user
function (its time argument is the step's end time; the state is the step's start).
"""
from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from common.exustate import ode2_views


class Recorder:
    """Record ``q_idx`` coordinates with their velocities and ``a_idx`` accelerations.

    ``check(q, qd) -> str`` returns what diverged ("" if nothing) and runs every
    ``check_every`` steps; ``extras`` are callables ``f(mbs) -> array`` evaluated at each output
    (on the state nearest after the output time, not interpolated).
    """

    def __init__(self, mbs, dt_out: float, step: float, q_idx, a_idx=(), check: Callable | None = None,
                 check_every: int = 1, extras: dict | None = None, name: str = "run"):
        self.mbs, self.dt_out, self.step = mbs, dt_out, step
        self.q_idx, self.a_idx = np.asarray(q_idx, int), np.asarray(a_idx, int)
        self.check, self.check_every, self.extras, self.name = check, max(1, check_every), extras or {}, name
        self.out = {k: [] for k in ("t", "q", "qd", "acc", *self.extras)}   # outputs not yet taken
        self.count = 0                                                       # outputs made so far
        self.last: dict = {}
        self.steps = 0
        self.checked = 0              # steps made at the last divergence check
        self.t_prev = -math.inf       # time of the previous call
        self.problem = ""
        self.views = None             # live views of the system's ODE2 state (common.exustate), from the first step

    def pre_step(self, mbs, t) -> bool:
        """Pre-step user function body; returns False (stop) when the state diverged.  ``t``: its
        time argument, the time the state is recorded at (what GetTime returns there too)."""
        t_now = t
        h_next = max(self.step, t_now - self.t_prev)      # the coming step is at most this long
        self.t_prev = t_now
        self.steps += 1
        t_k, tol = self.count * self.dt_out, 1e-9 * self.dt_out
        output = t_k <= t_now + tol
        read = output or t_k < t_now + h_next - tol       # or the coming step may pass over t_k
        check = self.check is not None and self.steps - self.checked >= self.check_every * (1 if read else 2)
        if not (read or check):
            return True                       # nothing to keep from this state
        if self.views is None:
            self.views = ode2_views(mbs)
        x, xd, xdd = self.views
        now = {"t": t_now, "q": x[self.q_idx], "qd": xd[self.q_idx], "acc": xdd[self.a_idx]}
        if check:
            self.checked = self.steps
            problem = self.check(now["q"], now["qd"])
            if problem:
                self.problem = f"{self.name} diverged at t = {t_now:.6f} s: {problem}"
                return False
        last, k = self.last, self.count
        while k * self.dt_out <= t_now + tol:
            t_k = k * self.dt_out
            if not last or t_now - t_k <= tol:             # on the output time (or the first state)
                for key in ("q", "qd", "acc"):
                    self.out[key].append(now[key])
            else:
                w = (t_k - last["t"]) / (t_now - last["t"])
                for key in ("q", "qd", "acc"):
                    self.out[key].append((1.0 - w) * last[key] + w * now[key])
            for key, f in self.extras.items():
                self.out[key].append(np.asarray(f(mbs)))
            self.out["t"].append(t_k)
            k += 1
        self.count = k
        self.last = now
        return True

    def state(self) -> dict[str, np.ndarray]:
        """Everything needed to continue recording (for a checkpoint), as plain arrays."""
        st = {f"out_{k}": np.asarray(v, float) for k, v in self.out.items()}
        st["steps"], st["count"], st["checked"] = np.int64(self.steps), np.int64(self.count), np.int64(self.checked)
        st["t_prev"] = np.float64(self.t_prev)
        st.update({f"last_{k}": np.asarray(v, float) for k, v in self.last.items()})
        return st

    def restore(self, st: dict) -> None:
        """Continue from :meth:`state`."""
        self.out = {k: list(st[f"out_{k}"]) for k in self.out}
        self.out["t"] = [float(x) for x in self.out["t"]]
        self.steps = int(st["steps"])
        self.count = int(st["count"]) if "count" in st else len(self.out["t"])
        self.checked = int(st["checked"]) if "checked" in st else self.steps
        self.t_prev = float(st["t_prev"]) if "t_prev" in st else -math.inf
        self.last = {k: (float(st[f"last_{k}"]) if k == "t" else st[f"last_{k}"]) for k in ("t", "q", "qd", "acc")
                     if f"last_{k}" in st}

    def arrays(self) -> dict[str, np.ndarray]:
        """The outputs not yet taken as arrays (first axis: output time)."""
        return {k: np.asarray(v) for k, v in self.out.items()}

    def take(self) -> dict[str, np.ndarray]:
        """:meth:`arrays`, then forget them (results written in chunks, not held in memory)."""
        out = self.arrays()
        self.out = {k: [] for k in self.out}
        return out

    def last_state(self):
        """(t, q, qd) of the state before the last step that was read, or None."""
        return (self.last["t"], self.last["q"], self.last["qd"]) if self.last else None
