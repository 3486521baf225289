"""Nav2 map_server formats: trinary, scale and raw modes, negate, thresholds, alpha, errors."""
import cv2
import numpy as np
import pytest

from dec_common.occupancy_map import FREE, OCCUPIED, UNKNOWN, MapError, interpret_image, load_map


def write_map(tmp_path, pixels, name="m", image_ext="pgm", **keys):
    cv2.imwrite(str(tmp_path / f"{name}.{image_ext}"), np.asarray(pixels, dtype=np.uint8))
    meta = {"image": f"{name}.{image_ext}", "resolution": 0.1, "origin": "[1.0, 2.0, 0.0]",
            "occupied_thresh": 0.65, "free_thresh": 0.196}
    meta.update(keys)
    (tmp_path / f"{name}.yaml").write_text("".join(f"{k}: {v}\n" for k, v in meta.items()))
    return tmp_path / f"{name}.yaml"


GREYS = [[0, 100, 205, 254, 255]]     # black .. white


def test_trinary_default_and_row_order(tmp_path):
    m = load_map(write_map(tmp_path, [[0, 254], [254, 205]]))
    # image row 0 is the top: grid row 1
    assert m.grid.tolist() == [[FREE, UNKNOWN], [OCCUPIED, FREE]]
    assert m.origin == (1.0, 2.0, 0.0) and m.resolution == 0.1
    assert m.occupied(1.05, 2.15) and not m.occupied(1.15, 2.15)


def test_trinary_thresholds_and_negate(tmp_path):
    # p = 1 - grey/255: 0 -> 1.0, 100 -> 0.608, 205 -> 0.19608 (just above free_thresh: unknown), 254, 255 -> ~0
    assert load_map(write_map(tmp_path, GREYS)).grid[0].tolist() == [OCCUPIED, UNKNOWN, UNKNOWN, FREE, FREE]
    assert load_map(write_map(tmp_path, GREYS, occupied_thresh=0.6)).grid[0].tolist()[:2] == [OCCUPIED, OCCUPIED]
    # negate: p = grey/255: 0 -> 0 free, 100 -> 0.39 unknown, 205 -> 0.80 occupied
    negated = load_map(write_map(tmp_path, GREYS, negate=1)).grid[0].tolist()
    assert negated == [FREE, UNKNOWN, OCCUPIED, OCCUPIED, OCCUPIED]
    assert load_map(write_map(tmp_path, GREYS, negate="true")).grid[0].tolist() == negated


def test_scale_mode_interpolates_between_thresholds(tmp_path):
    grid = load_map(write_map(tmp_path, GREYS, mode="scale")).grid[0].tolist()
    # grey 100: p = 0.6078 -> round(100 * (0.6078 - 0.196) / (0.65 - 0.196)) = 91
    assert grid == [OCCUPIED, 91, 0, FREE, FREE]   # 205: round(100 * 0.00008 / 0.454) = 0


def test_raw_mode_keeps_values(tmp_path):
    grid = load_map(write_map(tmp_path, [[0, 37, 100, 101, 255]], mode="raw")).grid[0].tolist()
    assert grid == [0, 37, 100, UNKNOWN, UNKNOWN]


def test_alpha_makes_unknown(tmp_path):
    rgba = np.zeros((1, 2, 4), dtype=np.uint8)
    rgba[..., :3] = 255
    rgba[0, 0, 3] = 255
    rgba[0, 1, 3] = 10
    cv2.imwrite(str(tmp_path / "a.png"), rgba)
    (tmp_path / "a.yaml").write_text("image: a.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    assert load_map(tmp_path / "a.yaml").grid[0].tolist() == [FREE, UNKNOWN]
    assert interpret_image(np.array([[255.0]]), np.array([[0]]), "scale", False, 0.65, 0.196)[0, 0] == UNKNOWN


@pytest.mark.parametrize("keys, message", [
    ({"mode": "fancy"}, "'mode' must be"), ({"origin": "[0, 0]"}, "exactly 3 values"),
    ({"resolution": 0}, "'resolution' must be > 0"), ({"negate": "maybe"}, "'negate'"),
    ({"free_thresh": 0.7}, "free_thresh < occupied_thresh"), ({"image": "missing.pgm"}, "cannot read map image")])
def test_bad_yaml_is_refused_with_the_reason(tmp_path, keys, message):
    with pytest.raises(MapError, match=message):
        load_map(write_map(tmp_path, GREYS, **keys))
