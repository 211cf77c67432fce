"""Small helpers for TetViz pipelines in Python."""

import os

__all__ = ["data_dir", "real_data", "embedded_data"]


def data_dir():
    """Folder of the real datasets: $TETVIZ_DATA, else ../shared/data next to the
    source tree; None when neither exists."""
    env = os.environ.get("TETVIZ_DATA")
    if env and os.path.isdir(env):
        return env
    from . import _config

    if os.path.isdir(_config.DATA_DIR):
        return os.path.normpath(_config.DATA_DIR)
    return None


def real_data(name):
    """Full path of a real dataset, or None."""
    d = data_dir()
    if d is None:
        return None
    p = os.path.join(d, name)
    return p if os.path.exists(p) else None


def embedded_data(name):
    """Full path of a dataset the project generates itself (Data/)."""
    from . import _config

    return os.path.join(_config.EMBEDDED_DATA_DIR, name)
