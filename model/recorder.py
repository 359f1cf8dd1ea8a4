"""Recording of an Exudyn run on an equally spaced output grid, with divergence checks.

The solver's steps are uneven where it reduces the step, measured data are not: the recorder
interpolates the chosen coordinates linearly between the states before and after each step onto
``k * dt_out``.  It reads the system vectors only where an output or a divergence check needs
them: at the state that reaches an output time (taken as it is when it lies on it, as with a
step that divides the output interval), at the state before it when the coming step passes over
the output time without landing on it, and for a check, which rides on those reads once
``check_every`` steps have passed and forces a read after twice that.  Used from a pre-step user
function, whose time argument is the coming step's end time while the state is still that of its
start: each state is recorded with its own time (Exudyn's ``StartOfStep`` time there), and the
state a solve ends with, which no pre-step call sees, by :meth:`Recorder.finish` after the solve.
"""
from __future__ import annotations

from collections.abc import Callable

import exudyn as exu
import numpy as np

from common.exustate import ode2_views

_CUR, _SOS = exu.ConfigurationType.Current, exu.ConfigurationType.StartOfStep


class Recorder:
    """Record ``q_idx`` coordinates with their velocities and ``a_idx`` accelerations.

    ``check(q, qd) -> str`` returns what diverged ("" if nothing) and runs every
    ``check_every`` steps; ``extras`` are callables ``f(mbs) -> array`` evaluated at each output
    (on the state nearest after the output time, not interpolated).
    """

    def __init__(self, mbs, dt_out: float, q_idx, a_idx=(), check: Callable | None = None,
                 check_every: int = 1, extras: dict | None = None, name: str = "run"):
        self.mbs, self.sd, self.dt_out = mbs, mbs.systemData, dt_out
        self.q_idx, self.a_idx = np.asarray(q_idx, int), np.asarray(a_idx, int)
        self.check, self.check_every, self.extras, self.name = check, max(1, check_every), extras or {}, name
        self.out = {k: [] for k in ("t", "q", "qd", "acc", *self.extras)}   # outputs not yet taken
        self.count = 0                                                       # outputs made so far
        self.last: dict = {}
        self.steps = 0
        self.checked = 0              # steps made at the last divergence check
        self.problem = ""
        self.views = None             # live views of the system's ODE2 state (common.exustate), from the first step

    def pre_step(self, mbs, t) -> bool:
        """Pre-step user function body; returns False (stop) when the state diverged.  ``t``: its
        time argument, the end time of the coming step."""
        self.steps += 1
        return self._read(mbs, self.sd.GetTime(_SOS), t, self.check is not None)

    def finish(self, mbs) -> None:
        """Record the state a solve ended with (call after ``SolveDynamic``)."""
        t = self.sd.GetTime(_CUR)
        self._read(mbs, t, t, False)

    def _read(self, mbs, t_now: float, t_end: float, may_check: bool) -> bool:
        """Record the current state, of time ``t_now`` [s], before a step to ``t_end``."""
        t_k, tol = self.count * self.dt_out, 1e-9 * self.dt_out
        output = t_k <= t_now + tol
        read = output or t_k < t_end - tol                # or the coming step passes over t_k
        check = may_check and self.steps - self.checked >= self.check_every * (1 if read else 2)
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
        st.update({f"last_{k}": np.asarray(v, float) for k, v in self.last.items()})
        return st

    def restore(self, st: dict) -> None:
        """Continue from :meth:`state`."""
        self.out = {k: list(st[f"out_{k}"]) for k in self.out}
        self.out["t"] = [float(x) for x in self.out["t"]]
        self.steps = int(st["steps"])
        self.count = int(st["count"]) if "count" in st else len(self.out["t"])
        self.checked = int(st["checked"]) if "checked" in st else self.steps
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
