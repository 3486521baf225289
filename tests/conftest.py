"""The long scenario tours (marker ``scenarios``) run in `make scenarios` (DEC_SCENARIOS=all, or a comma
list of scenario names); `make test` keeps the short ones only."""
import os


def pytest_collection_modifyitems(config, items):
    wanted = os.environ.get("DEC_SCENARIOS", "")
    if wanted == "all":
        return
    names = {n.strip() for n in wanted.split(",") if n.strip()}
    keep, drop = [], []
    for item in items:
        marker = item.get_closest_marker("scenarios")
        if marker is None or (names and any(n in item.nodeid for n in names)):
            keep.append(item)
        else:
            drop.append(item)
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = keep
