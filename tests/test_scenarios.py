"""Simulated visitor scenarios (config/sim/*.yaml with a ``test:`` section), each a whole tour through the
tour_sim profile whose outcome is checked from the TourEvents (dec_launch.tour_scenarios). The two short
ones run in `make test`; all of them in `make scenarios` (tools/scenarios.py prints the table). Each run
folder also gets the tour report."""
import os
from pathlib import Path

import pytest

from dec_common.testing import ros_env
from dec_launch.tour_scenarios import (
    check_outcome,
    load_scenario_test,
    outcome_line,
    profile_has_navigation,
    run_scenario,
    scenario_tests,
)

# a tour takes minutes on a loaded machine: more than the suite's 300 s per test
pytestmark = [pytest.mark.process, pytest.mark.timeout(900)]
IN_MAKE_TEST = ("visitor_declines", "visitor_never_answers")   # short: no exhibit, or no speech to recognise


def _run_dir(name: str, tmp_path: Path) -> Path:
    base = os.environ.get("DEC_SCENARIO_RUNS")
    return Path(base) / name if base else tmp_path / name


def _params():
    return [pytest.param(name, marks=() if name in IN_MAKE_TEST else pytest.mark.scenarios, id=name)
            for name in scenario_tests()]


def test_every_scenario_test_section_is_valid():
    names = scenario_tests()
    assert set(IN_MAKE_TEST) <= set(names)
    for name in names:
        test = load_scenario_test(name)
        assert test.expect and test.description, name


@pytest.mark.parametrize("name", _params())
def test_scenario(name, tmp_path):
    test = load_scenario_test(name)
    if "navigation" in test.requires and not profile_has_navigation("tour_sim"):
        pytest.skip("needs navigation in the tour_sim profile (pepper_navmap's navigator)")
    run = run_scenario(test, _run_dir(name, tmp_path), env=ros_env())
    tail = run.output[-2500:]
    failed = [line for line in run.output.splitlines() if "[launch] FAILED" in line]
    assert run.returncode == 0, f"launch exit {run.returncode}: {failed[-1] if failed else ''}\n{tail}"
    assert "behavior_controller ends the launch" in run.output, f"the mission did not end the launch\n{tail}"
    problems = check_outcome(run.events, test.expect)
    assert not problems, "; ".join(problems) + f"\n{name}: {outcome_line(run.events)}"
    report = (run.run_dir / "report.html")
    assert report.is_file() and (run.run_dir / "report.png").is_file(), tail
    assert "Transcript" in report.read_text(encoding="utf-8")
