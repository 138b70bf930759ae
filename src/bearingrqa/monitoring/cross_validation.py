"""Grouped cross-validation of the monitoring models (SPEC §14): the models and their dummies, leave-one-group-out
splits, repeated cross-validated predictions, and the group bootstrap of a metric with its interval and the
paired gain of one model over another.
"""

from __future__ import annotations

import numpy as np

from bearingrqa.monitoring.tasks import LOWER_IS_BETTER, MonitoringSettings


def make_model(kind: str, settings: MonitoringSettings):
    """The configured scikit-learn estimator: a Pipeline of StandardScaler and RidgeCV / LogisticRegression
    (class-balanced) / RandomForest (seeded, one thread)."""
    from sklearn.ensemble import RandomForestClassifier, RandomForestRegressor
    from sklearn.linear_model import LogisticRegression, RidgeCV
    from sklearn.pipeline import make_pipeline
    from sklearn.preprocessing import StandardScaler

    forest = {"n_estimators": settings.n_estimators, "random_state": settings.seed, "n_jobs": 1}
    choice = settings.regression if kind == "regression" else settings.classification
    learners = {
        ("regression", "ridge"): lambda: RidgeCV(alphas=settings.ridge_alphas),
        ("regression", "random_forest"): lambda: RandomForestRegressor(**forest),
        ("classification", "logistic"): lambda: LogisticRegression(C=settings.logistic_c, class_weight="balanced",
                                                                    solver="newton-cg", max_iter=1000),
        ("classification", "random_forest"): lambda: RandomForestClassifier(class_weight="balanced", **forest),
    }
    if (kind, choice) not in learners:
        raise ValueError(f"no {kind} model {choice!r}: choose one of "
                         f"{', '.join(c for k, c in learners if k == kind)}")
    return make_pipeline(StandardScaler(), learners[(kind, choice)]())


def make_dummy(kind: str, y: np.ndarray | None = None):
    """The baseline: the training fold's mean (regression), or the majority class of ``y`` (all rows of the scope)
    predicted in every fold (classification). A constant class has balanced accuracy 1/k, the chance level; a
    majority refitted per fold falls below it under leave-one-group-out, since the group left out is short in
    the training data of exactly the classes it holds."""
    from sklearn.dummy import DummyClassifier, DummyRegressor

    if kind == "regression":
        return DummyRegressor(strategy="mean")
    classes, counts = np.unique(y, return_counts=True)
    return DummyClassifier(strategy="constant", constant=classes[np.argmax(counts)])


def group_splits(groups: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Leave one group out: (train, test) row indices, one split per group."""
    from sklearn.model_selection import LeaveOneGroupOut

    return list(LeaveOneGroupOut().split(np.zeros(len(groups)), groups=groups))


def scorer(metric: str):
    """``score(estimator, X, y)`` for permutation importance, larger is better: −MAE or balanced accuracy
    (:func:`metric_draws`, much faster than sklearn's scorers for the thousands of calls)."""
    sign = -1.0 if LOWER_IS_BETTER[metric] else 1.0

    def score(estimator, X: np.ndarray, y: np.ndarray) -> float:
        return sign * float(metric_draws(metric, y, estimator.predict(X), np.zeros(len(y), dtype=int))[0])

    return score


def cross_validated(estimator, X: np.ndarray, y: np.ndarray, splits, scoring=None, repeats: int = 5,
                    seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
    """Out-of-fold predictions of ``estimator`` over ``splits`` (sklearn ``cross_validate``), the fold of each row
    and, with ``scoring`` (a scorer), the permutation importances on each held-out fold, (n_features,
    folds × repeats)."""
    import sklearn
    from sklearn.inspection import permutation_importance
    from sklearn.model_selection import cross_validate

    predicted = np.empty(len(y), dtype=y.dtype)
    fold = np.empty(len(y), dtype=int)
    importances = []
    # X is finite (design() drops the rest): skip sklearn's per-call checks, thousands of them in the importance
    with sklearn.config_context(assume_finite=True, skip_parameter_validation=True):
        cv = cross_validate(estimator, X, y, cv=splits, return_estimator=True, return_indices=True, n_jobs=1)
        for k, (model, test) in enumerate(zip(cv["estimator"], cv["indices"]["test"], strict=True)):
            predicted[test] = model.predict(X[test])
            fold[test] = k
            if scoring is not None:  # on the scaled features: the same permutations, one validation less per call
                result = permutation_importance(model[-1], model[:-1].transform(X[test]), y[test], scoring=scoring,
                                                n_repeats=repeats, random_state=seed + k, n_jobs=1)
                importances.append(result.importances)
    return predicted, fold, (np.hstack(importances) if importances else None)


def group_bootstrap(codes: np.ndarray, n_draws: int, rng: np.random.Generator) -> np.ndarray:
    """Resamples of the groups with replacement as counts, (n_draws, n_groups): how often each group is drawn."""
    n_groups = int(codes.max()) + 1
    draws = rng.integers(n_groups, size=(n_draws, n_groups))
    counts = np.zeros((n_draws, n_groups))
    np.add.at(counts, (np.repeat(np.arange(n_draws), n_groups), draws.ravel()), 1.0)
    return counts


def metric_draws(metric: str, y_true: np.ndarray, y_pred: np.ndarray, codes: np.ndarray,
                 counts: np.ndarray | None = None) -> np.ndarray:
    """``metric`` (MAE or balanced accuracy) of the predictions, once per row of ``counts`` (each group's rows
    weighted by its count); without ``counts`` the plain value (a 1-element array). Balanced accuracy: mean over
    the classes present of each class's recall, as sklearn's ``balanced_accuracy_score``."""
    n_groups = int(codes.max()) + 1
    counts = np.ones((1, n_groups)) if counts is None else counts
    if metric == "MAE":
        err = np.bincount(codes, np.abs(y_true.astype(float) - y_pred.astype(float)), n_groups)
        return counts @ err / (counts @ np.bincount(codes, minlength=n_groups))
    classes, cls = np.unique(y_true, return_inverse=True)
    total = np.zeros((n_groups, len(classes)))
    correct = np.zeros((n_groups, len(classes)))
    np.add.at(total, (codes, cls), 1.0)
    np.add.at(correct, (codes, cls), (y_true == y_pred).astype(float))
    with np.errstate(invalid="ignore", divide="ignore"):
        recall = (counts @ correct) / (counts @ total)
    return np.nanmean(recall, axis=1)


def interval(draws: np.ndarray, confidence: float) -> tuple[float, float]:
    """Percentile interval of bootstrap draws."""
    tail = 100 * (1 - confidence) / 2
    low, high = np.nanpercentile(draws, [tail, 100 - tail])
    return float(low), float(high)


def gain(metric: str, better: np.ndarray, worse: np.ndarray) -> np.ndarray:
    """How much ``better`` improves on ``worse``: MAE(worse) − MAE(better), or the balanced-accuracy difference."""
    return worse - better if LOWER_IS_BETTER[metric] else better - worse
