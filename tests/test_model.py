"""The data model's values cross process boundaries (the planner worker, Hydra's
joblib and Ray launchers) by pickle, and stay read-only on the other side."""

import pickle

import pytest

from tampkit.model import Failure, GeometricState, Pose, Stage


def test_failure_and_geometric_state_pickle_and_stay_read_only():
    failure = Failure(Stage.MOTION, "no_path", "no path to cup1", {"object": "cup1", "joints": [1, 2]})
    state = GeometricState({"cup1": Pose((0.1, 0.2, 0.3)), "tray": Pose((0.0, 0.0, 0.7), (0.0, 0.0, 0.0, 1.0))})

    copies = pickle.loads(pickle.dumps((failure, state)))

    assert copies == (failure, state)
    with pytest.raises(TypeError):
        copies[0].details["object"] = "cup2"  # type: ignore[index]
    with pytest.raises(TypeError):
        copies[1].poses["cup1"] = Pose((0.0, 0.0, 0.0))  # type: ignore[index]
