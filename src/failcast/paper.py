"""Numbers the paper reports for its learning results (Sections 3.3 and 3.5), as published."""

# Section 3.3: test-set metrics, mean and standard deviation (R² as a fraction)
TEST_METRICS = {
    "axial_stress": {"r2": (0.84, 0.06), "mae": (9.87, 2.5), "mse": (246.95, 103.24)},
    "time_to_failure_ms": {"r2": (0.73, 0.13), "mae": (0.05, 0.02), "mse": (0.01, 0.0)},
}

# Section 3.5: R² of the verification runs, by test name
VERIFICATION_R2 = {
    "axial_stress": {
        "test11": 0.9913,
        "test21": 0.9389,
        "test31": 0.8299,
        "test41": 0.9444,
        "test12": 0.946,
        "test22": 0.893,
        "test32": 0.7518,
        "test42": 0.9444,
    },
    "time_to_failure_ms": {
        "test11": 0.9362,
        "test21": 0.9852,
        "test31": 0.4235,
        "test41": 0.8981,
        "test12": 0.3674,
        "test22": 0.7611,
        "test32": -1.08,
        "test42": 0.8981,
    },
}

# Section 3.4 (Fig. 11): the ranks of mean |SHAP| the text names, in the paper's
# feature names (its bonds ratio contributes nothing: last of seven)
SHAP_RANKS = {
    "axial_stress": {"vy_std": 1, "vx_std": 2, "vz_std": 3, "bonds": 7},
    "time_to_failure_ms": {"vx_std": 1, "bonds": 7},
}
