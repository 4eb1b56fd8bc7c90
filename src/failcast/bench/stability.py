"""How the small test rock behaves at and past the time-step guard, and at extreme settings.

``failcast-bench stability`` sweeps the time step of the small test rock up
to and past the engine's guard (lifted where needed with ``dt_safety``),
then runs it without damping, at twenty times the loading rate and with
extreme but legal bond parameters, and reports per case the relative change
of E and UCS against a run at 0.25 x critical, or which check stopped the
run: the engine's guard or the run's sanity check.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from failcast import engine
from failcast.bench.samples import SMALL_CYLINDER, SMALL_ROCK
from failcast.macro import MacroError
from failcast.parameters import Loading, MicroParameters
from failcast.sanity import UnphysicalRun
from failcast.simulation import run_compression

# the stability runs: finer checkpoints, since large time steps reach failure
# within a few thousand steps; results are compared with a converged time step
STABILITY_LOADING = Loading(checkpoint_every=200)
CONVERGED_DT_FRACTION = 0.25
# (time step / critical estimate, the guard's dt_safety): up to the default
# guard, one refused by it, then past it with the guard lifted
STABILITY_STEPS = [
    (0.5, 1.0),
    (0.7, 1.0),
    (1.0, 1.0),
    (1.2, 1.0),
    (1.4, 2.0),
    (1.7, 2.0),
    (2.0, 3.0),
    (2.5, 3.0),
]
# (case, micro-parameter changes, loading changes) at the study's time step
STRESS_CASES = [
    ("no damping", {"damping": 0.0}, {}),
    ("20x loading rate", {}, {"platen_speed": 2.0, "ramp_steps": 200, "checkpoint_every": 20}),
    ("E_b 1e12 Pa, c_b 2e9 Pa", {"E_b": 1e12, "c_b": 2e9}, {}),
    ("tan_phi_b 10", {"tan_phi_b": 10.0}, {}),
    ("nu_b 0", {"nu_b": 0.0}, {}),
    ("nu_b 0.49", {"nu_b": 0.49}, {}),
]


def stability_benchmark(folder: Path) -> dict:
    loading = STABILITY_LOADING
    reference = run_compression(
        folder / "reference",
        SMALL_CYLINDER,
        SMALL_ROCK,
        dataclasses.replace(loading, dt_fraction=CONVERGED_DT_FRACTION),
    ).summary

    def outcome(name: str, micro: MicroParameters, case_loading: Loading) -> dict:
        try:
            summary = run_compression(folder / name, SMALL_CYLINDER, micro, case_loading).summary
        except (engine.EngineError, UnphysicalRun, MacroError) as stopped:
            return {
                "outcome": type(stopped).__name__,
                "message": str(stopped).splitlines()[0][:300],
            }
        return {
            "outcome": "ran",
            "youngs_modulus_change": round(
                summary["youngs_modulus"] / reference["youngs_modulus"] - 1, 5
            ),
            "ucs_change": round(summary["ucs"] / reference["ucs"] - 1, 5),
        }

    steps = [
        {
            "dt_fraction": dt_fraction,
            "dt_safety": dt_safety,
            **outcome(
                f"dt_{dt_fraction}",
                SMALL_ROCK,
                dataclasses.replace(loading, dt_fraction=dt_fraction, dt_safety=dt_safety),
            ),
        }
        for dt_fraction, dt_safety in STABILITY_STEPS
    ]
    cases = [
        {
            "case": case,
            **outcome(
                f"case_{index}",
                dataclasses.replace(SMALL_ROCK, **micro),
                dataclasses.replace(loading, **changes),
            ),
        }
        for index, (case, micro, changes) in enumerate(STRESS_CASES)
    ]
    return {
        "reference": {
            "dt_fraction": CONVERGED_DT_FRACTION,
            "youngs_modulus": reference["youngs_modulus"],
            "ucs": reference["ucs"],
        },
        "time_steps": steps,
        "stress_cases": cases,
    }
