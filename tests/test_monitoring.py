"""Clearance monitoring (issue 14): planted truths are recovered, the grouped split never leaks a bearing, shuffled
labels fall to the dummy, and what cannot be assessed says why."""

import numpy as np
import pandas as pd
import pytest
from sklearn.metrics import balanced_accuracy_score, mean_absolute_error

from bearingrqa.monitoring import (
    DUMMY,
    NOT_ASSESSED,
    POOLED,
    MonitoringSettings,
    assess,
    cross_validated,
    group_bootstrap,
    group_splits,
    make_model,
    metric_draws,
)

SETS = {"rqa": ("rqa",), "classical": ("raw", "cond"), "both": ("rqa", "raw", "cond")}
FAST = {"feature_sets": SETS, "comparisons": (("both", "classical"),), "bootstrap": 300, "importance_set": None,
        "per_speed": False, "seed": 5}


def rig_table(n_bearings=8, rics=(8.0, 16.0, 25.0, 32.0, 40.0, 48.0), speeds=(10.0, 30.0), n_noise=6, seed=0,
              decades_per_um=0.02):
    """A feature table whose raw RMS (m/s²) rises with the operating clearance by ``decades_per_um`` decades per µm
    (times a per-bearing factor and noise); every other feature is noise."""
    rng = np.random.default_rng(seed)
    rows, index = [], []
    for b in range(n_bearings):
        offset = rng.normal(0.0, 0.05)  # decades
        for ric in rics:
            for speed in speeds:
                operating = ric + rng.normal(0.0, 1.0)
                row = {"bearing": f"B{b + 1:02d}", "ric_um": ric, "speed_hz": speed, "operating_ric_um": operating,
                       "raw_rms_mean": 10 ** (decades_per_um * operating + offset + rng.normal(0.0, 0.05))}
                row.update({f"{g}_noise{k}_{s}": rng.normal() for g in ("rqa", "raw", "cond")
                            for k in range(n_noise) for s in ("mean", "std")})
                rows.append(row)
                index.append(f"B{b + 1:02d}_ric{ric:g}um_{speed:g}Hz")
    return pd.DataFrame(rows, index=pd.Index(index, name="id"))


def scores_of(result, task, feature_set, model=None, scope=POOLED):
    s = result.scores
    rows = s[(s.task == task) & (s.scope == scope) & (s.feature_set == feature_set)]
    return rows[rows.model == DUMMY].iloc[0] if model == DUMMY else rows[rows.model != DUMMY].iloc[0]


def test_the_regression_recovers_a_clearance_planted_in_the_rms():
    table = rig_table()
    result = assess(table, MonitoringSettings(**FAST))
    assert result.status == "ok"
    classical, dummy = scores_of(result, "regression", "classical"), scores_of(result, "regression", "classical",
                                                                                DUMMY)
    assert classical["value"] < 0.3 * dummy["value"] and classical["high"] < dummy["low"]
    rqa = scores_of(result, "regression", "rqa")  # noise only: no better than the mean
    assert rqa["low"] <= dummy["value"] * 1.05
    p = result.predictions
    p = p[(p.task == "regression") & (p.feature_set == "classical") & (p.model != DUMMY)]
    slope = np.polyfit(p["true"].astype(float), p["predicted"].astype(float), 1)[0]
    assert slope == pytest.approx(1.0, abs=0.15)
    comparison = result.comparisons.set_index(["task", "scope", "a", "b"]).loc[("regression", POOLED, "classical",
                                                                                DUMMY)]
    assert comparison["low"] > 0 and comparison["share_positive"] == 1.0
    level = scores_of(result, "level", "classical")
    assert level["low"] > 1 / 6  # above the majority's 1/6 of six balanced levels
    assert scores_of(result, "level", "classical", DUMMY)["value"] == pytest.approx(1 / 6)


def test_the_grouped_split_never_puts_a_bearing_in_training_and_test():
    table = rig_table(n_bearings=5, speeds=(10.0,))
    groups = table["bearing"].to_numpy()
    splits = group_splits(groups)
    assert len(splits) == 5
    for train, test in splits:
        assert len(set(groups[test])) == 1 and set(groups[train]).isdisjoint(groups[test])
        assert len(train) + len(test) == len(groups)
    # a feature that names the bearing, with a target fixed per bearing: only a leaking split could use it
    rng = np.random.default_rng(2)
    per_bearing = dict(zip(sorted(set(groups)), rng.uniform(10, 40, 5), strict=True))
    code = dict(zip(sorted(set(groups)), rng.permutation(5).astype(float), strict=True))
    y = np.array([per_bearing[g] for g in groups])
    X = np.column_stack([np.eye(5)[[int(code[g]) for g in groups]], rng.normal(size=(len(groups), 2))])
    model = make_model("regression", MonitoringSettings(**FAST))
    grouped, fold, _ = cross_validated(model, X, y, splits)
    from sklearn.model_selection import KFold

    leaky, _, _ = cross_validated(model, X, y, list(KFold(5, shuffle=True, random_state=0).split(X)))
    assert mean_absolute_error(y, leaky) < 0.1 * mean_absolute_error(y, grouped)
    for k in np.unique(fold):
        assert len(set(groups[fold == k])) == 1


def test_labels_shuffled_across_bearings_fall_to_the_dummy():
    table = rig_table(decades_per_um=0.05, seed=4)
    rng = np.random.default_rng(9)
    order = rng.permutation(len(table))
    for column in ("operating_ric_um", "ric_um"):
        table[column] = table[column].to_numpy()[order]
    result = assess(table, MonitoringSettings(**FAST))
    for feature_set in SETS:
        model, dummy = (scores_of(result, "regression", feature_set, m) for m in (None, DUMMY))
        assert model["value"] >= dummy["low"], feature_set  # an MAE no better than the dummy's interval allows
        for task, chance in (("level", 1 / 6), ("normal", 1 / 2)):
            model, dummy = (scores_of(result, task, feature_set, m) for m in (None, DUMMY))
            assert dummy["value"] == pytest.approx(chance)  # a constant class: balanced accuracy 1/k
            assert model["low"] <= chance, (task, feature_set)
    gains = result.comparisons[result.comparisons.b == DUMMY]
    assert (gains["low"] <= 0).all()  # no gain over the dummy beyond its interval


def test_metrics_equal_sklearn_and_the_bootstrap_resamples_groups():
    rng = np.random.default_rng(0)
    codes = np.repeat(np.arange(6), 7)
    y = rng.choice(["CN", "not CN", "C3"], size=len(codes))
    pred = np.where(rng.random(len(codes)) < 0.6, y, "CN")
    assert metric_draws("balanced_accuracy", y, pred, codes)[0] == pytest.approx(balanced_accuracy_score(y, pred))
    yr, pr = rng.normal(size=len(codes)), rng.normal(size=len(codes))
    assert metric_draws("MAE", yr, pr, codes)[0] == pytest.approx(mean_absolute_error(yr, pr))
    counts = group_bootstrap(codes, 500, np.random.default_rng(1))
    assert counts.shape == (500, 6) and np.all(counts.sum(axis=1) == 6)
    draws = metric_draws("MAE", yr, pr, codes, counts)
    # a resample of all six groups once each is the plain value
    assert metric_draws("MAE", yr, pr, codes, np.ones((1, 6)))[0] == pytest.approx(mean_absolute_error(yr, pr))
    assert draws.std() > 0


def test_one_bearing_is_not_assessed_with_the_reason():
    table = rig_table(n_bearings=1)
    result = assess(table, MonitoringSettings(**FAST))
    assert result.status.startswith(NOT_ASSESSED) and "bearing" in result.status and "≥ 2" in result.status
    assert set(result.scores["status"]) == {NOT_ASSESSED} and result.predictions.empty
    assert set(result.comparisons["status"]) == {NOT_ASSESSED}


def test_any_column_can_be_the_target_or_the_group():
    table = rig_table(n_bearings=4, speeds=(10.0, 30.0), rics=(16.0, 32.0))
    table["fault"] = np.where(table["raw_rms_mean"] > table["raw_rms_mean"].median(), "worn", "new")
    table["rig"] = np.where(table["bearing"] < "B03", "rig A", "rig B")
    settings = MonitoringSettings(**{**FAST, "target": "fault", "classes": "fault", "normal_class": None,
                                     "group": "rig", "per_speed": True})
    result = assess(table, settings)
    reg = result.scores[result.scores.task == "regression"]
    assert set(reg["status"]) == {NOT_ASSESSED} and "not numeric" in reg["reason"].iloc[0]
    level = result.scores[(result.scores.task == "level") & (result.scores.status == "ok")]
    assert set(level["scope"]) == {POOLED, "10 Hz", "30 Hz"} and set(level["n_groups"]) == {2}
    one_value = assess(table.assign(ric_um=25.0), MonitoringSettings(**FAST))
    assert (one_value.scores.query("task == 'level'")["reason"].str.contains("1 value")).all()


def test_settings_from_the_default_config(config):
    settings = MonitoringSettings.from_config(config)
    assert settings.target == "operating_ric_um" and settings.group == "bearing"
    assert settings.normal_range == tuple(config["bearing"]["clearance_classes_um"]["CN"])
    assert {"rqa", "classical", "both"} <= set(settings.feature_sets)
    assert [t.name for t in settings.tasks()] == ["regression", "level", "normal"]
    config["monitoring"]["normal_class"] = "C9"
    with pytest.raises(ValueError, match="C9"):
        MonitoringSettings.from_config(config)
