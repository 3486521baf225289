"""navmap_tool: plan (text and JSON) and render on the project's map, errors with exit codes."""
import json

import cv2
import pytest

from dec_common.paths import config_dir
from pepper_navmap.navmap_tool import main

MAP = str(config_dir() / "maps" / "dec_exhibition.yaml")
MASK = str(config_dir() / "maps" / "dec_exhibition_keepout.yaml")


def test_plan_prints_path_length_and_time(capsys):
    assert main(["plan", MAP, "--start", "1.5", "4.5", "--goal", "9.9", "3.9"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("path: ") and " m, planned in " in out
    assert main(["plan", MAP, "--start", "1.5", "4.5", "--goal", "10.0", "7.0", "--keepout", MASK, "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["path"][0] == [1.5, 4.5] and result["path"][-1] == [10.0, 7.0]
    assert 8.5 < result["length_m"] < 10.5 and result["planning_time_ms"] > 0


def test_render_writes_a_png(tmp_path, capsys):
    out = tmp_path / "map.png"
    assert main(["render", MAP, "--start", "1.5", "4.5", "--goal", "10.0", "7.0", "--keepout", MASK,
                 "-o", str(out), "--scale", "2"]) == 0
    img = cv2.imread(str(out))
    assert img.shape == (360, 480, 3)
    # the keep-out corner is violet, a wall black, the start green
    assert tuple(img[10, 470]) != (255, 255, 255) and tuple(img[2, 2]) == (0, 0, 0)
    assert img[360 - 180, 60][1] > 150 and img[360 - 180, 60][2] < 60    # BGR: green start at (1.5, 4.5)


def test_errors_exit_with_a_reason(tmp_path, capsys):
    assert main(["plan", MAP, "--start", "1.5", "4.5", "--goal", "11.0", "8.0", "--keepout", MASK]) == 1
    assert "too close" in capsys.readouterr().err
    assert main(["plan", str(tmp_path / "none.yaml"), "--start", "0", "0", "--goal", "1", "1"]) == 2
    assert "cannot read map YAML" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["plan", MAP, "--start", "1.5"])
